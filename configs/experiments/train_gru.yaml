# Training the ST-P3 GRU refiner on logs, once per representation (the OccNet paper's planning table
# is the whole ST-P3 planner on each input): each row's planner argmin on the training split, on
# that row's own BEV stack, is its GRU's input, the logged expert future the target. Each model goes
# to results/train_gru/<row>/ (gru.pt, planner.yaml); configs/planners/stp3_gru*.yaml name them.
version: v1.0-synth
train_split: synth_train
val_split: synth_val      # reported (loss per epoch, the summary's L2); chooses nothing
selection_fraction: 0.1   # of synth_train's scenes, held out by name hash to choose the epoch kept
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
model: {hidden: 256, in_channels: 9, bev_downsample: 4, steps: 6}
training: {learning_rate: 0.0005, weight_decay: 0.01, grad_clip: 35.0, batch_size: 16, seed: 0}
epochs: 5   # four models in the main job's time budget (about 4 min in all on 2 cores)
max_train_samples: 0
max_val_samples: 0
