# The rows `occloop regress` drives through the scenario library (scenarios/): the same ST-P3
# planner (closed-loop variant) on boxes, the exact occupancy and segmentation, and the
# PDM-Closed-like rule-based anchor, and ST-P3's lane-keeping variant on the exact occupancy. The
# library comes from the command line, not from here.
#   occloop regress scenarios/ --config configs/experiments/regress_default.yaml --jobs 2 --out results/regress
rows:
  - {name: "Bbox GT", source: gt_boxes, rasterizer: boxes, planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Occupancy GT (full)", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Segmentation GT", source: gt_segmentation_occupancy, rasterizer: segmentation,
     planner: configs/planners/stp3_closedloop.yaml}
  - {name: "PDM-Closed-like (occupancy)", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/pdm_closed.yaml}
  - {name: "Occupancy GT (full), lane-keeping", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/stp3_lanekeeping.yaml}
params: {replan_rate_hz: 10, controller: lqr_pid, end_on_collision: true}
scoring: ../scoring/nuplan_closedloop.yaml
