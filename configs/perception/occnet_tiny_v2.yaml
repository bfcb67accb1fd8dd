# OccNet tiny's second recipe, trained to replace models/occnet_tiny (it becomes occnet_tiny.yaml
# with its checkpoint). The architecture of occnet_tiny.yaml (ResNet-18 of base width 16, a 50 x 50
# BEV of 64, voxel stages Z 2/4/8, heads for occupancy + flow, BEV segmentation and 3-D detection)
# with image features also at stride 8 (three FPN levels: a car at 20 m spans a few feature cells
# of the 112 x 200 images, not one); trained on configs/synth/occnet_train.yaml (114 scenes, 5,814
# key frames, the default set's world), labels resampled to the 2 x 2 x 1 m grid with foreground
# priority (cars keep the coarse voxels they fill a quarter of, pedestrians and cones survive),
# the temporal state carried through whole scenes (data.temporal streams: no frame runs twice),
# class-balanced occupancy, a positive weight on the rare BEV layers and the detection loss a
# quarter of the reference's weight (it was 82% of the total).
model:
  kind: occnet
  input:
    channels: [CAM_FRONT, CAM_FRONT_RIGHT, CAM_FRONT_LEFT, CAM_BACK, CAM_BACK_LEFT, CAM_BACK_RIGHT]
    image_size: [112, 200]
  backbone: {depth: 18, base_width: 16, norm: group, out_stages: [1, 2, 3]}
  fpn: {channels: 64, levels: 3}
  grid: {bev_h: 50, bev_w: 50, range: [-50, -50, -5, 50, 50, 3], occupancy: [8, 50, 50],
         segmentation: [100, 100]}
  encoder: {embed_dims: 64, heads: 4, temporal_points: 4, spatial_points: 8, anchors: 4, ffn_dims: 128,
            layers: 1}
  decoder: {z: [2, 4, 8], channels: [32, 32, 16], layers_per_stage: 1, ffn_ratio: 2}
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
