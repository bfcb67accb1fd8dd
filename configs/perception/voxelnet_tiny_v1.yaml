# VoxelNet at OccNet tiny's size (configs/perception/occnet_tiny_v1.yaml), for the tiny comparison: the
# same images, backbone, FPN and schedule; 2 x 50 x 50 voxel queries of 64 built from the images by
# three 3-D query layers (the paper's baseline: 4 x 200 x 200 by three), lifted to the 8 x 16 column.
# VoxelNet tiny's first recipe: its checkpoint was shipped until the third recipe
# (voxelnet_tiny.yaml) replaced it.
model:
  kind: voxelnet
  input:
    channels: [CAM_FRONT, CAM_FRONT_RIGHT, CAM_FRONT_LEFT, CAM_BACK, CAM_BACK_LEFT, CAM_BACK_RIGHT]
    image_size: [112, 200]
  backbone: {depth: 18, base_width: 16, norm: group, out_stages: [2, 3]}
  fpn: {channels: 64, levels: 2}
  grid: {bev_h: 50, bev_w: 50, range: [-50, -50, -5, 50, 50, 3], occupancy: [8, 50, 50],
         segmentation: [100, 100]}
  encoder: {embed_dims: 64, heads: 4, temporal_points: 4, spatial_points: 8, anchors: 4, ffn_dims: 128,
            layers: 3}
  voxelnet_z: 2                 # voxel queries 2 x 50 x 50 of 64
  lift: {z: 8, channels: 16}   # Linear(2 x 64 -> 8 x 16) per BEV cell
  heads: {classes: 16, hidden: 32, flow: true, free_score: 0.25, class_prior: 0.01, segmentation_classes: 4,
          detection: {queries: 100, layers: 2, points: 4, max_boxes: 100}}
data:
  queue: 2
train:
  epochs: 6
  batch_size: 1
  learning_rate: 1.0e-3
  backbone_lr_multiplier: 1.0   # from scratch: no ImageNet weights to preserve
  weight_decay: 0.01
  grad_clip: 35
  warmup_iterations: 50
  warmup_ratio: 0.333333
  min_lr_ratio: 0.001
