metric_classes: vehicle_pedestrian
report:
  compare:
    []
  snapshots: 4
version: v1.0-synth
split: synth_val
samples:
  map: true
  can_bus: true
  past: 3
  future: 6
  scenes:
    []
  occupancy_index: occupancy/openocc_v1/occ_gt_val.json
rows:
  - name: Bbox GT
    source: gt_boxes
    source_options:
      path: ""
      score_threshold: 0.29999999999999999
    noise:
      name: ""
      drop: 0
      position_sigma_m: 0
      yaw_sigma_rad: 0
      false_positives: 0
      false_positive_range_m: 30
      dilate: 0
      erode: 0
      seed: 0
    target: none
    rasterizer: boxes
    classes: vehicle_pedestrian
    planner: configs/planners/stp3.yaml
  - name: Occupancy GT
    source: gt_occupancy
    source_options:
      path: ""
      score_threshold: 0.29999999999999999
    noise:
      name: ""
      drop: 0
      position_sigma_m: 0
      yaw_sigma_rad: 0
      false_positives: 0
      false_positive_range_m: 30
      dilate: 0
      erode: 0
      seed: 0
    target: none
    rasterizer: occupancy
    classes: vehicle_pedestrian
    planner: configs/planners/stp3.yaml
  - name: Occupancy GT (full)
    source: gt_occupancy
    source_options:
      path: ""
      score_threshold: 0.29999999999999999
    noise:
      name: ""
      drop: 0
      position_sigma_m: 0
      yaw_sigma_rad: 0
      false_positives: 0
      false_positive_range_m: 30
      dilate: 0
      erode: 0
      seed: 0
    target: none
    rasterizer: occupancy
    classes: full
    planner: configs/planners/stp3.yaml
  - name: Segmentation GT
    source: gt_segmentation
    source_options:
      path: ""
      score_threshold: 0.29999999999999999
    noise:
      name: ""
      drop: 0
      position_sigma_m: 0
      yaw_sigma_rad: 0
      false_positives: 0
      false_positive_range_m: 30
      dilate: 0
      erode: 0
      seed: 0
    target: none
    rasterizer: segmentation
    classes: vehicle_pedestrian
    planner: configs/planners/stp3.yaml
  - name: Bbox GT
    source: gt_boxes
    source_options:
      path: ""
      score_threshold: 0.29999999999999999
    noise:
      name: "detector: drop 20%, 0.5 m, 1 FP"
      drop: 0.20000000000000001
      position_sigma_m: 0.5
      yaw_sigma_rad: 0.050000000000000003
      false_positives: 1
      false_positive_range_m: 30
      dilate: 0
      erode: 0
      seed: 0
    target: none
    rasterizer: boxes
    classes: vehicle_pedestrian
    planner: configs/planners/stp3.yaml
  - name: Occupancy GT
    source: gt_occupancy
    source_options:
      path: ""
      score_threshold: 0.29999999999999999
    noise:
      name: ""
      drop: 0
      position_sigma_m: 0
      yaw_sigma_rad: 0
      false_positives: 0
      false_positive_range_m: 30
      dilate: 0
      erode: 1
      seed: 0
    target: none
    rasterizer: occupancy
    classes: vehicle_pedestrian
    planner: configs/planners/stp3.yaml
  - name: Occupancy GT (full)
    source: gt_occupancy
    source_options:
      path: ""
      score_threshold: 0.29999999999999999
    noise:
      name: ""
      drop: 0
      position_sigma_m: 0
      yaw_sigma_rad: 0
      false_positives: 0
      false_positive_range_m: 30
      dilate: 0
      erode: 1
      seed: 0
    target: none
    rasterizer: occupancy
    classes: full
    planner: configs/planners/stp3.yaml
  - name: Occupancy GT (full)
    source: gt_occupancy
    source_options:
      path: ""
      score_threshold: 0.29999999999999999
    noise:
      name: ""
      drop: 0
      position_sigma_m: 0
      yaw_sigma_rad: 0
      false_positives: 0
      false_positive_range_m: 30
      dilate: 1
      erode: 0
      seed: 0
    target: none
    rasterizer: occupancy
    classes: full
    planner: configs/planners/stp3.yaml
  - name: Segmentation GT
    source: gt_segmentation
    source_options:
      path: ""
      score_threshold: 0.29999999999999999
    noise:
      name: ""
      drop: 0
      position_sigma_m: 0
      yaw_sigma_rad: 0
      false_positives: 0
      false_positive_range_m: 30
      dilate: 0
      erode: 1
      seed: 0
    target: none
    rasterizer: segmentation
    classes: vehicle_pedestrian
    planner: configs/planners/stp3.yaml
  - name: Bbox GT, GRU-refined
    source: gt_boxes
    source_options:
      path: ""
      score_threshold: 0.29999999999999999
    noise:
      name: ""
      drop: 0
      position_sigma_m: 0
      yaw_sigma_rad: 0
      false_positives: 0
      false_positive_range_m: 30
      dilate: 0
      erode: 0
      seed: 0
    target: none
    rasterizer: boxes
    classes: vehicle_pedestrian
    planner: configs/planners/stp3_gru.yaml
  - name: Bbox GT, ompl_curves
    source: gt_boxes
    source_options:
      path: ""
      score_threshold: 0.29999999999999999
    noise:
      name: ""
      drop: 0
      position_sigma_m: 0
      yaw_sigma_rad: 0
      false_positives: 0
      false_positive_range_m: 30
      dilate: 0
      erode: 0
      seed: 0
    target: none
    rasterizer: boxes
    classes: vehicle_pedestrian
    planner: configs/planners/ompl_curves.yaml
  - name: Constant velocity
    source: gt_boxes
    source_options:
      path: ""
      score_threshold: 0.29999999999999999
    noise:
      name: ""
      drop: 0
      position_sigma_m: 0
      yaw_sigma_rad: 0
      false_positives: 0
      false_positive_range_m: 30
      dilate: 0
      erode: 0
      seed: 0
    target: none
    rasterizer: boxes
    classes: vehicle_pedestrian
    planner: configs/planners/constant_velocity.yaml
  - name: Stop
    source: gt_boxes
    source_options:
      path: ""
      score_threshold: 0.29999999999999999
    noise:
      name: ""
      drop: 0
      position_sigma_m: 0
      yaw_sigma_rad: 0
      false_positives: 0
      false_positive_range_m: 30
      dilate: 0
      erode: 0
      seed: 0
    target: none
    rasterizer: boxes
    classes: vehicle_pedestrian
    planner: configs/planners/stop.yaml
  - name: Bbox pred (file)
    source: pred_boxes
    source_options:
      path: predictions/detections.json
      score_threshold: 0.29999999999999999
    noise:
      name: ""
      drop: 0
      position_sigma_m: 0
      yaw_sigma_rad: 0
      false_positives: 0
      false_positive_range_m: 30
      dilate: 0
      erode: 0
      seed: 0
    target: none
    rasterizer: boxes
    classes: vehicle_pedestrian
    planner: configs/planners/stp3.yaml
  - name: Occupancy pred (file)
    source: pred_occupancy
    source_options:
      path: predictions/occupancy/occ_pred.json
      score_threshold: 0.29999999999999999
    noise:
      name: ""
      drop: 0
      position_sigma_m: 0
      yaw_sigma_rad: 0
      false_positives: 0
      false_positive_range_m: 30
      dilate: 0
      erode: 0
      seed: 0
    target: none
    rasterizer: occupancy
    classes: vehicle_pedestrian
    planner: configs/planners/stp3.yaml
  - name: Occupancy pred (OccNet)
    source: occnet
    source_options:
      path: ""
      score_threshold: 0.29999999999999999
    noise:
      name: ""
      drop: 0
      position_sigma_m: 0
      yaw_sigma_rad: 0
      false_positives: 0
      false_positive_range_m: 30
      dilate: 0
      erode: 0
      seed: 0
    target: none
    rasterizer: occupancy
    classes: vehicle_pedestrian
    planner: configs/planners/stp3.yaml
max_samples: 0
export_dir: ""
bootstrap: 1000
seed: 0
