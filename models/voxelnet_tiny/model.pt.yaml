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
  free_score: 0.34999999999999998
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

