model:
  kind: voxelnet
  input:
    channels:
      - CAM_FRONT
      - CAM_FRONT_RIGHT
      - CAM_FRONT_LEFT
      - CAM_BACK
      - CAM_BACK_LEFT
      - CAM_BACK_RIGHT
    image_size:
      - 112
      - 200
  backbone:
    depth: 18
    base_width: 16
    norm: group
    out_stages:
      - 1
      - 2
      - 3
    weights: ""
  fpn:
    channels: 64
    levels: 3
  grid:
    frame: lidar
    bev_h: 50
    bev_w: 50
    range:
      - -50
      - -50
      - -5
      - 50
      - 50
      - 3
    occupancy:
      - 16
      - 100
      - 100
    segmentation:
      - 100
      - 100
  encoder:
    embed_dims: 64
    heads: 4
    temporal_points: 4
    spatial_points: 8
    anchors: 4
    ffn_dims: 128
    layers: 3
  decoder:
    z:
      - 2
      - 4
      - 8
      - 16
    channels:
      - 128
      - 128
      - 64
      - 64
    layers_per_stage: 1
    ffn_ratio: 2
  lift:
    z: 8
    channels: 16
  voxelnet_z: 2
  heads:
    classes: 16
    hidden: 32
    flow: true
    free_score: 0.25
    class_prior: 0.01
    upsample:
      - 2
      - 2
      - 2
    segmentation_classes: 4
    detection:
      queries: 100
      layers: 2
      points: 4
      max_boxes: 100
data:
  version: v1.0-synth
  train_split: synth_train
  val_split: synth_val
  train_occupancy_index: occupancy/openocc_v1/occ_gt_train.json
  val_occupancy_index: occupancy/openocc_v1/occ_gt_val.json
  queue: 2
  max_train_frames: 0
  max_val_frames: 0
  resample: foreground_priority
  min_foreground_fraction: 0.25
  temporal: streams
  streams: 16
  synth_config: configs/synth/occnet_train.yaml
train:
  epochs: 1
  batch_size: 1
  learning_rate: 0.00050000000000000001
  backbone_lr_multiplier: 1
  weight_decay: 0.01
  grad_clip: 35
  warmup_iterations: 200
  warmup_ratio: 0.33333299999999999
  min_lr_ratio: 0.001
  seed: 0
  losses:
    occupancy: 4
    flow: 0.25
    segmentation: 1
    detection_classes: 0.5
    detection_boxes: 0.0625
    occupancy_class_balance: inverse_sqrt_frequency
    occupancy_class_weight_max: 10
    segmentation_pos_weight:
      - 1
      - 4
      - 10
      - 10
  validate_every: 1
  resume_every: 500
  init_from: models/voxelnet_tiny_v2_epoch1/model.pt
  calibrate_free_score:
    candidates:
      - 0.14999999999999999
      - 0.20000000000000001
      - 0.25
      - 0.29999999999999999
      - 0.34999999999999998
      - 0.40000000000000002
      - 0.45000000000000001
      - 0.5
      - 0.55000000000000004
      - 0.59999999999999998
      - 0.65000000000000002
      - 0.69999999999999996
    objective: sum
published:
  parameters_m: ~
  iou_geo: ~
  miou: ~
