# VoxelNet tiny's second recipe, whose first epoch (models/voxelnet_tiny_v2_epoch1) the third recipe
# (voxelnet_tiny.yaml) starts from: voxelnet_tiny_v1.yaml's model with the image features also at
# stride 8, trained by OccNet tiny's second recipe (configs/perception/occnet_tiny_v2.yaml: its
# set, labels, temporal streams, losses and schedule), so that the tiny comparison differs in the
# model alone.
model:
  kind: voxelnet
  input:
    channels: [CAM_FRONT, CAM_FRONT_RIGHT, CAM_FRONT_LEFT, CAM_BACK, CAM_BACK_LEFT, CAM_BACK_RIGHT]
    image_size: [112, 200]
  backbone: {depth: 18, base_width: 16, norm: group, out_stages: [1, 2, 3]}
  fpn: {channels: 64, levels: 3}
  grid: {bev_h: 50, bev_w: 50, range: [-50, -50, -5, 50, 50, 3], occupancy: [8, 50, 50],
         segmentation: [100, 100]}
  encoder: {embed_dims: 64, heads: 4, temporal_points: 4, spatial_points: 8, anchors: 4, ffn_dims: 128,
            layers: 3}
  voxelnet_z: 2                 # voxel queries 2 x 50 x 50 of 64
  lift: {z: 8, channels: 16}   # Linear(2 x 64 -> 8 x 16) per BEV cell
  heads: {classes: 16, hidden: 32, flow: true, free_score: 0.25, class_prior: 0.01, segmentation_classes: 4,
          detection: {queries: 100, layers: 2, points: 4, max_boxes: 100}}
data:
  synth_config: configs/synth/occnet_train.yaml
  queue: 2
  temporal: streams
  streams: 16
  resample: foreground_priority
  min_foreground_fraction: 0.25
train:
  epochs: 2
  batch_size: 1
  learning_rate: 1.0e-3
  backbone_lr_multiplier: 1.0   # from scratch: no ImageNet weights to preserve
  weight_decay: 0.01
  grad_clip: 35
  warmup_iterations: 200
  warmup_ratio: 0.333333
  min_lr_ratio: 0.001
  resume_every: 500
  losses:
    occupancy: 4.0
    occupancy_class_balance: inverse_sqrt_frequency
    occupancy_class_weight_max: 10
    flow: 0.25
    segmentation: 1.0
    segmentation_pos_weight: [1, 4, 10, 10]
    detection_classes: 0.5
    detection_boxes: 0.0625
