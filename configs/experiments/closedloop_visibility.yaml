# What seeing only what the sensors see does to the planners: each ST-P3 row with the oracle's
# observation and with the visibility filter (boxes without a LiDAR return dropped, occupancy the
# cameras do not reach freed), replanning at 2 Hz (the filter costs ~60 ms a replan).
# Run: occloop closedloop --config configs/experiments/closedloop_visibility.yaml --out DIR
# The filter is a setting of the experiment; this file's rows are the visible ones, and
# closedloop_default.yaml at 2 Hz gives the oracle's numbers for the same scenarios.
# closedloop_visibility_object.yaml is the same at occupancy_level: object (seen objects kept whole).
rows:
  - {name: "Bbox GT (visible)", source: gt_boxes, rasterizer: boxes, planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Occupancy GT (full, visible)", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/stp3_closedloop.yaml}
  - {name: "PDM-Closed-like (occupancy, visible)", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/pdm_closed.yaml}
scenarios:
  - ../../scenarios/stopped_vehicle.yaml
  - ../../scenarios/protruding_load.yaml
  - ../../scenarios/grid_traffic.yaml
  - ../../scenarios/red_light.yaml
params:
  replan_rate_hz: 2
  visibility: {boxes: true, occupancy: true, occupancy_level: voxel, sensor_rig: ../sensors/nuscenes_rig.yaml}
scoring: ../scoring/nuplan_closedloop.yaml
bootstrap: 1000
seed: 0
