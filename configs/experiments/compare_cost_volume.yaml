# What ST-P3's learned cost volume does, per representation: the argmin and the GRU-refined planner,
# each without and with the volume (trained by configs/experiments/train_gru_cost_volume.yaml into
# results/train_gru_cost_volume/; the GRUs without it by train_gru.yaml, the main job's).
#   occloop compare --config configs/experiments/compare_cost_volume.yaml --out results/compare_cost_volume
version: v1.0-synth
split: synth_val
samples:
  past: 3
  future: 6
  occupancy_index: occupancy/openocc_v1/occ_gt_val.json
bootstrap: 1000
seed: 0
sections:
  - {first_row: "Bbox GT", caption: "**The argmin** (no refinement), without and with the learned cost volume:"}
  - {first_row: "Bbox GT, GRU-refined", caption: "**The whole ST-P3 planner** (GRU-refined), without and with the learned cost volume:"}
rows:
  - {name: "Bbox GT", source: gt_boxes, rasterizer: boxes}
  - {name: "Bbox GT, learned volume", source: gt_boxes, rasterizer: boxes,
     planner: results/train_gru_cost_volume/Bbox_GT/planner_argmin.yaml}
  - {name: "Occupancy GT", source: gt_occupancy, rasterizer: occupancy, classes: vehicle_pedestrian}
  - {name: "Occupancy GT, learned volume", source: gt_occupancy, rasterizer: occupancy, classes: vehicle_pedestrian,
     planner: results/train_gru_cost_volume/Occupancy_GT/planner_argmin.yaml}
  - {name: "Occupancy GT (full)", source: gt_occupancy, rasterizer: occupancy, classes: full}
  - {name: "Occupancy GT (full), learned volume", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: results/train_gru_cost_volume/Occupancy_GT__full_/planner_argmin.yaml}
  - {name: "Segmentation GT", source: gt_segmentation_occupancy, rasterizer: segmentation}
  - {name: "Segmentation GT, learned volume", source: gt_segmentation_occupancy, rasterizer: segmentation,
     planner: results/train_gru_cost_volume/Segmentation_GT/planner_argmin.yaml}
  - {name: "Bbox GT, GRU-refined", source: gt_boxes, rasterizer: boxes, planner: configs/planners/stp3_gru.yaml}
  - {name: "Bbox GT, GRU-refined, learned volume", source: gt_boxes, rasterizer: boxes,
     planner: results/train_gru_cost_volume/Bbox_GT/planner.yaml}
  - {name: "Occupancy GT, GRU-refined", source: gt_occupancy, rasterizer: occupancy, classes: vehicle_pedestrian, planner: configs/planners/stp3_gru_occupancy.yaml}
  - {name: "Occupancy GT, GRU-refined, learned volume", source: gt_occupancy, rasterizer: occupancy, classes: vehicle_pedestrian,
     planner: results/train_gru_cost_volume/Occupancy_GT/planner.yaml}
  - {name: "Occupancy GT (full), GRU-refined", source: gt_occupancy, rasterizer: occupancy, classes: full, planner: configs/planners/stp3_gru_occupancy_full.yaml}
  - {name: "Occupancy GT (full), GRU-refined, learned volume", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: results/train_gru_cost_volume/Occupancy_GT__full_/planner.yaml}
  - {name: "Segmentation GT, GRU-refined", source: gt_segmentation_occupancy, rasterizer: segmentation, planner: configs/planners/stp3_gru_segmentation.yaml}
  - {name: "Segmentation GT, GRU-refined, learned volume", source: gt_segmentation_occupancy, rasterizer: segmentation,
     planner: results/train_gru_cost_volume/Segmentation_GT/planner.yaml}
