# VoxelNet R50, the paper's voxel baseline (the public code's voxelformer "tiny" config): 4 x 200 x
# 200 voxel queries of 256 built directly from the images by three 3-D query layers (voxel temporal
# self-attention, voxel spatial cross-attention), each column lifted to 16 x 128 by one Linear.
#
published: {parameters_m: 72, iou_geo: 37.59, miou: 19.06}   # the paper's tables (reference.md section 3)
model:
  kind: voxelnet
  input:
    channels: [CAM_FRONT, CAM_FRONT_RIGHT, CAM_FRONT_LEFT, CAM_BACK, CAM_BACK_LEFT, CAM_BACK_RIGHT]
    image_size: [450, 800]
  backbone: {depth: 50, base_width: 64, norm: group, out_stages: [3]}
  fpn: {channels: 256, levels: 1}
  grid: {bev_h: 200, bev_w: 200, range: [-50, -50, -5, 50, 50, 3], occupancy: [16, 200, 200],
         segmentation: [200, 200]}
  encoder: {embed_dims: 256, heads: 8, temporal_points: 4, spatial_points: 8, anchors: 4, ffn_dims: 512,
            layers: 3}
  voxelnet_z: 4                  # voxel queries 4 x 200 x 200 of 256, built from the images by 3-D layers
  lift: {z: 16, channels: 128}   # Linear(4 x 256 -> 16 x 128) per BEV cell
  # No detection head here, so that the parameter count compares with the paper's occupancy model;
  # BEVFormer's would be detection: {queries: 900, layers: 6, points: 4, max_boxes: 300}.
  heads: {classes: 16, hidden: 128, flow: false, free_score: 0.25, class_prior: 0.01, segmentation_classes: 4}
data:
  queue: 3
train:
  epochs: 24
  batch_size: 1
  learning_rate: 2.0e-4
  backbone_lr_multiplier: 0.1
  weight_decay: 0.01
  grad_clip: 35
  warmup_iterations: 500
  warmup_ratio: 0.333333
  min_lr_ratio: 0.001
