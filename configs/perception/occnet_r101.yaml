# OccNet R101 at the paper's size (the public code's hybrid "base" config): ResNet-101 stages 2-4
# into a three-level FPN (the public config: "4 is OOM"; its DCNv2 in stages 3-4 are plain 3 x 3
# convolutions here), one BEV encoder layer, the cascade of four voxel stages, full 1600 x 900 images,
# a queue of 4. Train where a GPU is (README, "OccNet").
published: {iou_geo: 41.08, miou: 26.98}   # the paper's tables (reference.md section 3)
model:
  kind: occnet
  input:
    channels: [CAM_FRONT, CAM_FRONT_RIGHT, CAM_FRONT_LEFT, CAM_BACK, CAM_BACK_LEFT, CAM_BACK_RIGHT]
    image_size: [900, 1600]
  backbone: {depth: 101, base_width: 64, norm: group, out_stages: [1, 2, 3]}
  fpn: {channels: 256, levels: 3}
  grid: {bev_h: 200, bev_w: 200, range: [-50, -50, -5, 50, 50, 3], occupancy: [16, 200, 200],
         segmentation: [200, 200]}
  encoder: {embed_dims: 256, heads: 8, temporal_points: 4, spatial_points: 8, anchors: 4, ffn_dims: 512,
            layers: 1}
  decoder: {z: [2, 4, 8, 16], channels: [128, 128, 64, 64], layers_per_stage: 1, ffn_ratio: 2}
  # No detection head here, so that the parameter count compares with the paper's occupancy model;
  # BEVFormer's would be detection: {queries: 900, layers: 6, points: 4, max_boxes: 300}.
  heads: {classes: 16, hidden: 128, flow: false, free_score: 0.25, class_prior: 0.01, segmentation_classes: 4}
data:
  queue: 4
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
