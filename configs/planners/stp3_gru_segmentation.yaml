# The ST-P3 planner with the GRU refiner that `occloop train-gru` (configs/experiments/train_gru.yaml)
# trains on segmentation (of the exact occupancy) inputs into results/train_gru/Segmentation_GT/; the main job trains it before the comparison.
base: stp3.yaml
set: {refiner.name: gru, refiner.checkpoint: results/train_gru/Segmentation_GT/gru.pt}
