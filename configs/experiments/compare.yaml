# The open-loop comparison of the OccNet paper's planning table on the synthetic validation split:
# the same ST-P3 planner and costs on box, occupancy and segmentation inputs, plus baselines.
version: v1.0-synth
split: synth_val
samples:
  past: 3
  future: 6
  occupancy_index: occupancy/openocc_v1/occ_gt_val.json
bootstrap: 1000
seed: 0
rows:
  - {name: "Bbox GT", source: gt_boxes, rasterizer: boxes}
  - {name: "Occupancy GT", source: gt_occupancy, rasterizer: occupancy, classes: vehicle_pedestrian}
  - {name: "Occupancy GT (full)", source: gt_occupancy, rasterizer: occupancy, classes: full}
  - {name: "Segmentation GT", source: gt_segmentation, rasterizer: segmentation}
  - {name: "Bbox GT, ompl_curves", source: gt_boxes, rasterizer: boxes, planner: configs/planners/ompl_curves.yaml}
  - {name: "Constant velocity", source: gt_boxes, rasterizer: boxes, planner: configs/planners/constant_velocity.yaml}
  - {name: "Stop", source: gt_boxes, rasterizer: boxes, planner: configs/planners/stop.yaml}
  - {name: "Occupancy pred (OccNet)", source: occnet, rasterizer: occupancy}
