# The rows `occloop regress` drives through the scenario library (scenarios/): the planners that can
# drive, ST-P3's lane-keeping variant and the PDM-Closed-like rule-based anchor, each on boxes, the
# exact occupancy and segmentation (the representation comparison), and ST-P3's closed-loop variant
# on the exact occupancy (the planner before the lane-keeping one). The library comes from the
# command line, not from here; its traffic scenarios run three seeds each.
#   occloop regress scenarios/ --config configs/experiments/regress_default.yaml --jobs 2 --out results/regress
rows:
  - {name: "Bbox GT, lane-keeping", source: gt_boxes, rasterizer: boxes, planner: configs/planners/stp3_lanekeeping.yaml}
  - {name: "Occupancy GT (full), lane-keeping", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/stp3_lanekeeping.yaml}
  - {name: "Segmentation GT, lane-keeping", source: gt_segmentation_occupancy, rasterizer: segmentation,
     planner: configs/planners/stp3_lanekeeping.yaml}
  - {name: "PDM-Closed-like (boxes)", source: gt_boxes, rasterizer: boxes, planner: configs/planners/pdm_closed.yaml}
  - {name: "PDM-Closed-like (occupancy)", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/pdm_closed.yaml}
  - {name: "PDM-Closed-like (segmentation)", source: gt_segmentation_occupancy, rasterizer: segmentation,
     planner: configs/planners/pdm_closed.yaml}
  - {name: "Occupancy GT (full)", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/stp3_closedloop.yaml}
params: {replan_rate_hz: 10, controller: lqr_pid, end_on_collision: true}
scoring: ../scoring/nuplan_closedloop.yaml
# Each planner's occupancy and segmentation against its boxes, and the lane-keeping planner against
# the closed-loop variant, on the same scenarios and seeds.
paired:
  - {row: "Occupancy GT (full), lane-keeping", versus: "Bbox GT, lane-keeping"}
  - {row: "Segmentation GT, lane-keeping", versus: "Bbox GT, lane-keeping"}
  - {row: "PDM-Closed-like (occupancy)", versus: "PDM-Closed-like (boxes)"}
  - {row: "PDM-Closed-like (segmentation)", versus: "PDM-Closed-like (boxes)"}
  - {row: "Occupancy GT (full), lane-keeping", versus: "Occupancy GT (full)"}
