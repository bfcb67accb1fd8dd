# OccNet at a size that trains on a 2-core CPU: the same architecture (BEV encoder, cascade voxel
# decoder, temporal state, heads: occupancy + flow, BEV segmentation, and a 3-D detection head of
# 100 queries and 2 layers) with a ResNet-18 of base width 16, a 50 x 50 BEV of 64 (2 m cells),
# three voxel stages (Z 2/4/8), trained on the labels resampled to its 8 x 50 x 50 grid (2 x 2 x 1 m
# voxels; evaluated on the 16 x 200 x 200 ground truth), images at 200 x 112. OccNet tiny's first
# recipe: its checkpoint was shipped until the third recipe (occnet_tiny.yaml) replaced it. The
# training tests start from it (a few frames, a few steps).
model:
  kind: occnet
  input:
    channels: [CAM_FRONT, CAM_FRONT_RIGHT, CAM_FRONT_LEFT, CAM_BACK, CAM_BACK_LEFT, CAM_BACK_RIGHT]
    image_size: [112, 200]
  backbone: {depth: 18, base_width: 16, norm: group, out_stages: [2, 3]}
  fpn: {channels: 64, levels: 2}
  grid: {bev_h: 50, bev_w: 50, range: [-50, -50, -5, 50, 50, 3], occupancy: [8, 50, 50],
         segmentation: [100, 100]}
  encoder: {embed_dims: 64, heads: 4, temporal_points: 4, spatial_points: 8, anchors: 4, ffn_dims: 128,
            layers: 1}
  decoder: {z: [2, 4, 8], channels: [32, 32, 16], layers_per_stage: 1, ffn_ratio: 2}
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
