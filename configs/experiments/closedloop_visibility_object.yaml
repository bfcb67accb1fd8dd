# The visibility experiment at the object level: the same rows and scenarios as
# closedloop_visibility.yaml, but an object (an actor or a static object) any of whose voxels a
# camera sees keeps all its voxels (what a model that completes shapes would output) instead of
# only its seen faces; boxes without a LiDAR return dropped as there.
# Run: occloop closedloop --config configs/experiments/closedloop_visibility_object.yaml --out DIR
rows:
  - {name: "Bbox GT (visible)", source: gt_boxes, rasterizer: boxes, planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Occupancy GT (full, visible objects)", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/stp3_closedloop.yaml}
  - {name: "PDM-Closed-like (occupancy, visible objects)", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/pdm_closed.yaml}
scenarios:
  - ../../scenarios/stopped_vehicle.yaml
  - ../../scenarios/protruding_load.yaml
  - ../../scenarios/grid_traffic.yaml
  - ../../scenarios/red_light.yaml
params:
  replan_rate_hz: 2
  visibility: {boxes: true, occupancy: true, occupancy_level: object, sensor_rig: ../sensors/nuscenes_rig.yaml}
scoring: ../scoring/nuplan_closedloop.yaml
bootstrap: 1000
seed: 0
