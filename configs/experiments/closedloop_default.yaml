# The main job's closed-loop comparison: the same ST-P3 planner (closed-loop variant: candidates
# start at the current speed) on box, occupancy and segmentation inputs, the same three with its
# lane-keeping variant (configs/planners/stp3_lanekeeping.yaml), the PDM-Closed-like
# rule-based anchor on the same three, and a constant-speed baseline, driving through SUMO traffic
# that reacts to the ego (a scenario with `seeds`: an episode per seed). The paired differences:
# each planner's occupancy and segmentation rows against its boxes, on the same scenarios.
rows:
  - {name: "Bbox GT", source: gt_boxes, rasterizer: boxes, planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Occupancy GT (full)", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Segmentation GT", source: gt_segmentation_occupancy, rasterizer: segmentation,
     planner: configs/planners/stp3_closedloop.yaml}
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
  - {name: "Constant velocity", source: gt_boxes, rasterizer: boxes, planner: configs/planners/constant_velocity.yaml}
scenarios:
  - ../../scenarios/stopped_vehicle.yaml
  - ../../scenarios/protruding_load.yaml
  - ../../scenarios/grid_traffic.yaml
  - ../../scenarios/red_light.yaml
params: {replan_rate_hz: 10, controller: lqr_pid, end_on_collision: true}
scoring: ../scoring/nuplan_closedloop.yaml
bootstrap: 1000
seed: 0
paired:
  - {row: "Occupancy GT (full)", versus: "Bbox GT"}
  - {row: "Segmentation GT", versus: "Bbox GT"}
  - {row: "Occupancy GT (full), lane-keeping", versus: "Bbox GT, lane-keeping"}
  - {row: "Segmentation GT, lane-keeping", versus: "Bbox GT, lane-keeping"}
  - {row: "PDM-Closed-like (occupancy)", versus: "PDM-Closed-like (boxes)"}
  - {row: "PDM-Closed-like (segmentation)", versus: "PDM-Closed-like (boxes)"}
  - {row: "Occupancy GT (full), lane-keeping", versus: "Occupancy GT (full)"}
