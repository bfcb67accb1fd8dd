# OccNet in the closed loop: the shipped tiny checkpoint (models/occnet_tiny) driving on cameras
# rendered from the simulated world at its input size, its detections, occupancy and segmentation
# one row each, beside the same planner on the ground truth of each representation; for the
# closed-loop variant of ST-P3 (stp3_closedloop.yaml, the "before" planner) and its lane-keeping
# planner (stp3_lanekeeping.yaml). Replanning at 2 Hz, the key-frame rate the model was trained at
# (its temporal state steps once per 0.5 s), keeps an episode to about one model pass a replan. The
# paired differences: each prediction row against the GT row of its representation and planner
# (what the model costs), and the model's occupancy against its boxes and segmentation.
rows:
  - {name: "Bbox GT", source: gt_boxes, rasterizer: boxes, planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Occupancy GT", source: gt_occupancy, rasterizer: occupancy, classes: vehicle_pedestrian,
     planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Segmentation GT", source: gt_segmentation_occupancy, rasterizer: segmentation,
     planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Bbox pred (OccNet)", source: occnet, rasterizer: boxes,
     source_options: {path: models/occnet_tiny/model.pt, score_threshold: 0.3}, planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Occupancy pred (OccNet)", source: occnet, rasterizer: occupancy, classes: vehicle_pedestrian,
     source_options: {path: models/occnet_tiny/model.pt}, planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Segmentation pred (OccNet)", source: occnet, rasterizer: segmentation,
     source_options: {path: models/occnet_tiny/model.pt, score_threshold: 0.5}, planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Bbox GT, lane-keeping", source: gt_boxes, rasterizer: boxes, planner: configs/planners/stp3_lanekeeping.yaml}
  - {name: "Occupancy GT, lane-keeping", source: gt_occupancy, rasterizer: occupancy, classes: vehicle_pedestrian,
     planner: configs/planners/stp3_lanekeeping.yaml}
  - {name: "Segmentation GT, lane-keeping", source: gt_segmentation_occupancy, rasterizer: segmentation,
     planner: configs/planners/stp3_lanekeeping.yaml}
  - {name: "Bbox pred (OccNet), lane-keeping", source: occnet, rasterizer: boxes,
     source_options: {path: models/occnet_tiny/model.pt, score_threshold: 0.3}, planner: configs/planners/stp3_lanekeeping.yaml}
  - {name: "Occupancy pred (OccNet), lane-keeping", source: occnet, rasterizer: occupancy, classes: vehicle_pedestrian,
     source_options: {path: models/occnet_tiny/model.pt}, planner: configs/planners/stp3_lanekeeping.yaml}
  - {name: "Segmentation pred (OccNet), lane-keeping", source: occnet, rasterizer: segmentation,
     source_options: {path: models/occnet_tiny/model.pt, score_threshold: 0.5}, planner: configs/planners/stp3_lanekeeping.yaml}
scenarios:
  - ../../scenarios/stopped_vehicle.yaml
  - ../../scenarios/protruding_load.yaml
  - ../../scenarios/grid_traffic.yaml
  - ../../scenarios/red_light.yaml
params: {replan_rate_hz: 2, controller: lqr_pid, end_on_collision: true}
scoring: ../scoring/nuplan_closedloop.yaml
bootstrap: 1000
seed: 0
paired:
  - {row: "Bbox pred (OccNet)", versus: "Bbox GT"}
  - {row: "Occupancy pred (OccNet)", versus: "Occupancy GT"}
  - {row: "Segmentation pred (OccNet)", versus: "Segmentation GT"}
  - {row: "Occupancy pred (OccNet)", versus: "Bbox pred (OccNet)"}
  - {row: "Occupancy pred (OccNet)", versus: "Segmentation pred (OccNet)"}
  - {row: "Bbox pred (OccNet), lane-keeping", versus: "Bbox GT, lane-keeping"}
  - {row: "Occupancy pred (OccNet), lane-keeping", versus: "Occupancy GT, lane-keeping"}
  - {row: "Segmentation pred (OccNet), lane-keeping", versus: "Segmentation GT, lane-keeping"}
  - {row: "Occupancy pred (OccNet), lane-keeping", versus: "Bbox pred (OccNet), lane-keeping"}
  - {row: "Occupancy pred (OccNet), lane-keeping", versus: "Segmentation pred (OccNet), lane-keeping"}
