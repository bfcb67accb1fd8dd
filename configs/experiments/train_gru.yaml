# Training the ST-P3 GRU refiner on logs: the planner's argmin on the training split (box inputs,
# as ST-P3's BEV segmentation) is the GRU's input, the logged expert future its target. The BEV
# stack is the feature map (no learned perception feature exists yet).
version: v1.0-synth
train_split: synth_train
val_split: synth_val      # reported (loss per epoch, the summary's L2); chooses nothing
selection_fraction: 0.1   # of synth_train's scenes, held out by name hash to choose the epoch kept
samples: {past: 3, future: 6}
source: gt_boxes
rasterizer: boxes
classes: vehicle_pedestrian
planner: configs/planners/stp3.yaml
model: {hidden: 256, in_channels: 9, bev_downsample: 4, steps: 6}
training: {learning_rate: 0.0005, weight_decay: 0.01, grad_clip: 35.0, batch_size: 16, seed: 0}
epochs: 25
max_train_samples: 0
max_val_samples: 0
