# The ST-P3 planner with the GRU refiner that `occloop train-gru` (configs/experiments/train_gru.yaml)
# trains on boxes inputs into results/train_gru/Bbox_GT/; the main job trains it before the comparison.
base: stp3.yaml
set: {refiner.name: gru, refiner.checkpoint: results/train_gru/Bbox_GT/gru.pt}
