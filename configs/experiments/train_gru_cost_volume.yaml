# The whole ST-P3 planner with its learned cost volume, once per representation: on each row's own
# BEV stack, first the cost volume (ST-P3's max-margin loss: the expert's cost below every allowed
# candidate's by the mean squared distance between them; the volume enters the planner as the
# `learned_volume` term, x100), then the GRU on the argmin that includes it. Each model goes to
# results/train_gru_cost_volume/<row>/: cost_volume.pt, gru.pt, planner.yaml (both) and
# planner_argmin.yaml (the volume without the GRU); configs/experiments/compare_cost_volume.yaml
# compares them with the planner without the volume.
#   occloop train-gru --config configs/experiments/train_gru_cost_volume.yaml --out results/train_gru_cost_volume
version: v1.0-synth
train_split: synth_train
val_split: synth_val      # reported (loss per epoch, the summary's L2); chooses nothing
selection_fraction: 0.1   # of synth_train's scenes, held out by name hash to choose the epochs kept
samples: {past: 3, future: 6}
train_occupancy_index: occupancy/openocc_v1/occ_gt_train.json   # for the occupancy rows
val_occupancy_index: occupancy/openocc_v1/occ_gt_val.json
rows:
  - {name: "Bbox GT", source: gt_boxes, rasterizer: boxes, planner: configs/planners/stp3.yaml}
  - {name: "Occupancy GT", source: gt_occupancy, rasterizer: occupancy, classes: vehicle_pedestrian,
     planner: configs/planners/stp3.yaml}
  - {name: "Occupancy GT (full)", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/stp3.yaml}
  - {name: "Segmentation GT", source: gt_segmentation_occupancy, rasterizer: segmentation,
     planner: configs/planners/stp3.yaml}
cost_volume:
  train: true
  epochs: 4
  model: {in_channels: 9, channels: 16, downsample: 4, steps: 6, speed_scale: 0.1}
  training: {loss: hinge, learning_rate: 0.003, weight_decay: 0.01, grad_clip: 35.0, batch_size: 16, seed: 0}
model: {hidden: 256, in_channels: 9, bev_downsample: 4, steps: 6}
training: {learning_rate: 0.0005, weight_decay: 0.01, grad_clip: 35.0, batch_size: 16, seed: 0}
epochs: 5
max_train_samples: 0
max_val_samples: 0
