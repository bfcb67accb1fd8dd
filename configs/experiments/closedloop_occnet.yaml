# OccNet in the closed loop: the shipped tiny checkpoint (models/occnet_tiny) driving on cameras
# rendered from the simulated world at its input size, its detections, occupancy and segmentation
# one row each, beside the same planner on the exact occupancy and on boxes. Replanning at 2 Hz,
# the key-frame rate the model was trained at (its temporal state steps once per 0.5 s), keeps an
# episode to about one model pass a replan.
rows:
  - {name: "Bbox GT", source: gt_boxes, rasterizer: boxes, planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Occupancy GT", source: gt_occupancy, rasterizer: occupancy, classes: vehicle_pedestrian,
     planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Bbox pred (OccNet)", source: occnet, rasterizer: boxes,
     source_options: {path: models/occnet_tiny/model.pt, score_threshold: 0.3}, planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Occupancy pred (OccNet)", source: occnet, rasterizer: occupancy, classes: vehicle_pedestrian,
     source_options: {path: models/occnet_tiny/model.pt}, planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Segmentation pred (OccNet)", source: occnet, rasterizer: segmentation,
     source_options: {path: models/occnet_tiny/model.pt, score_threshold: 0.5}, planner: configs/planners/stp3_closedloop.yaml}
scenarios:
  - ../../scenarios/stopped_vehicle.yaml
  - ../../scenarios/protruding_load.yaml
  - ../../scenarios/grid_traffic.yaml
  - ../../scenarios/red_light.yaml
params: {replan_rate_hz: 2, controller: lqr_pid, end_on_collision: true}
scoring: ../scoring/nuplan_closedloop.yaml
bootstrap: 1000
seed: 0
