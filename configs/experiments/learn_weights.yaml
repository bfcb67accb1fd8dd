# Learning the ST-P3 cost weights from the logs (max-margin, planning/learn) on box maps of the
# training split, then the open-loop comparison of hand-set and learned weights on the validation
# split for box, occupancy and full-occupancy inputs. Progress stays at its hand-set weight (the
# objective is invariant to a common scale of the weights).
version: v1.0-synth
train_split: synth_train
samples: {past: 3, future: 6}
source: gt_boxes
rasterizer: boxes
classes: vehicle_pedestrian
planner: configs/planners/stp3.yaml
max_train_samples: 300
learning: {margin_per_metre: 0.05, l2: 0.0001, softplus_beta: 20.0, max_iterations: 100, fixed_terms: [progress]}
evaluation: compare.yaml
evaluation_rows: ["Bbox GT", "Occupancy GT", "Occupancy GT (full)"]
