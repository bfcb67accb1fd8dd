# The ST-P3 planner with the GRU refiner that `occloop train-gru` (configs/experiments/train_gru.yaml)
# trains on occupancy (vehicle + pedestrian) inputs into results/train_gru/Occupancy_GT/; the main job trains it before the comparison.
base: stp3.yaml
set: {refiner.name: gru, refiner.checkpoint: results/train_gru/Occupancy_GT/gru.pt}
