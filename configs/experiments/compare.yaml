# The open-loop comparison of the OccNet paper's planning table on the synthetic validation split:
# the same ST-P3 planner and costs on box, occupancy and segmentation inputs, plus baselines.
version: v1.0-synth
split: synth_val
samples:
  past: 3
  future: 6
  occupancy_index: occupancy/openocc_v1/occ_gt_val.json
  # The route the log's ego drove, for the planners that follow one (the lane-keeping variant, the
  # PDM-like planner), as the closed loop on logs gives it; the other rows ignore it.
  route: logged
bootstrap: 1000
seed: 0
sections:
  - {first_row: "Bbox GT, GRU-refined", caption: "**The whole ST-P3 planner** (sampling, costs, GRU refinement; one GRU trained per representation on its own BEV stack):"}
  - {first_row: "Bbox GT", caption: "**The same planner's argmin** (no refinement):"}
  - {first_row: "Bbox GT, ompl_curves", caption: "**Baselines** (other planners on boxes; ST-P3's own segmentation labels, drawn from the boxes; the route-following planners of the closed loop on the logged route):"}
  - {first_row: "Bbox GT - noisy GT (detector: drop 20%, 0.5 m, 1 FP)", caption: "**Noisy GT** (each representation's sensitivity to perception errors, argmin):"}
  - {first_row: "Bbox pred (file)", caption: "**Predictions** (any model's outputs from files; OccNet tiny on the cameras, with its representation's GT-row planner):"}
rows:
  # The whole ST-P3 planner (sampling, costs, GRU refinement), its GRU trained per representation.
  - {name: "Bbox GT, GRU-refined", source: gt_boxes, rasterizer: boxes, planner: configs/planners/stp3_gru.yaml}
  - {name: "Occupancy GT, GRU-refined", source: gt_occupancy, rasterizer: occupancy, classes: vehicle_pedestrian,
     planner: configs/planners/stp3_gru_occupancy.yaml}
  - {name: "Occupancy GT (full), GRU-refined", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/stp3_gru_occupancy_full.yaml}
  - {name: "Segmentation GT, GRU-refined", source: gt_segmentation_occupancy, rasterizer: segmentation,
     planner: configs/planners/stp3_gru_segmentation.yaml}
  # The same planner's argmin (no refinement).
  - {name: "Bbox GT", source: gt_boxes, rasterizer: boxes}
  - {name: "Occupancy GT", source: gt_occupancy, rasterizer: occupancy, classes: vehicle_pedestrian}
  - {name: "Occupancy GT (full)", source: gt_occupancy, rasterizer: occupancy, classes: full}
  - {name: "Segmentation GT", source: gt_segmentation_occupancy, rasterizer: segmentation}
  # Baselines: other planners on boxes, and ST-P3's own segmentation labels (drawn from the boxes,
  # so equal to Bbox GT: out of the main comparison).
  - {name: "Bbox GT, ompl_curves", source: gt_boxes, rasterizer: boxes, planner: configs/planners/ompl_curves.yaml}
  - {name: "Constant velocity", source: gt_boxes, rasterizer: boxes, planner: configs/planners/constant_velocity.yaml}
  - {name: "Stop", source: gt_boxes, rasterizer: boxes, planner: configs/planners/stop.yaml}
  # The route-following planners of the closed loop on logs (by name: the loops side by side).
  - {name: "Bbox GT, lane-keeping", source: gt_boxes, rasterizer: boxes, planner: configs/planners/stp3_lanekeeping.yaml}
  - {name: "Occupancy GT (full), lane-keeping", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/stp3_lanekeeping.yaml}
  - {name: "Segmentation GT, lane-keeping", source: gt_segmentation_occupancy, rasterizer: segmentation,
     planner: configs/planners/stp3_lanekeeping.yaml}
  - {name: "PDM-like", source: gt_boxes, rasterizer: boxes, planner: configs/planners/pdm_closed.yaml}
  - {name: "Segmentation GT (from boxes, ST-P3's labels)", source: gt_segmentation, rasterizer: segmentation}
  # Noisy GT: each representation's sensitivity to perception errors without a trained model.
  - {name: "Bbox GT", source: gt_boxes, rasterizer: boxes,
     noise: {name: "detector: drop 20%, 0.5 m, 1 FP", drop: 0.2, position_sigma_m: 0.5, yaw_sigma_rad: 0.05, false_positives: 1}}
  - {name: "Occupancy GT", source: gt_occupancy, rasterizer: occupancy, classes: vehicle_pedestrian,
     noise: {erode: 1}}
  - {name: "Occupancy GT (full)", source: gt_occupancy, rasterizer: occupancy, classes: full, noise: {erode: 1}}
  - {name: "Occupancy GT (full)", source: gt_occupancy, rasterizer: occupancy, classes: full, noise: {dilate: 1}}
  - {name: "Segmentation GT", source: gt_segmentation_occupancy, rasterizer: segmentation, noise: {erode: 1}}
  # Predictions: any model's outputs from files (see README, "Open-loop evaluation"), and OccNet.
  - {name: "Bbox pred (file)", source: pred_boxes, rasterizer: boxes,
     source_options: {path: predictions/detections.json, score_threshold: 0.3}}
  - {name: "Occupancy pred (file)", source: pred_occupancy, rasterizer: occupancy, classes: vehicle_pedestrian,
     source_options: {path: predictions/occupancy/occ_pred.json}}
  # OccNet tiny (the shipped checkpoint, models/occnet_tiny) on the validation scenes' cameras, each
  # row with the planner of the GT row of its representation (Bbox GT, Occupancy GT, Segmentation
  # GT); its detections at score >= 0.3, as the file row's.
  - {name: "Bbox pred (OccNet)", source: occnet, rasterizer: boxes,
     source_options: {path: models/occnet_tiny/model.pt, score_threshold: 0.3}}
  - {name: "Occupancy pred (OccNet)", source: occnet, rasterizer: occupancy, classes: vehicle_pedestrian,
     source_options: {path: models/occnet_tiny/model.pt}}
  - {name: "Segmentation pred (OccNet)", source: occnet, rasterizer: segmentation,
     source_options: {path: models/occnet_tiny/model.pt, score_threshold: 0.5}}
  # The same three with the whole ST-P3 planner (as the paper's table): each with the GRU of its
  # representation's GT row (trained on GT inputs, as the paper's planner is trained once).
  - {name: "Bbox pred (OccNet), GRU-refined", source: occnet, rasterizer: boxes, planner: configs/planners/stp3_gru.yaml,
     source_options: {path: models/occnet_tiny/model.pt, score_threshold: 0.3}}
  - {name: "Occupancy pred (OccNet), GRU-refined", source: occnet, rasterizer: occupancy, classes: vehicle_pedestrian,
     planner: configs/planners/stp3_gru_occupancy.yaml, source_options: {path: models/occnet_tiny/model.pt}}
  - {name: "Segmentation pred (OccNet), GRU-refined", source: occnet, rasterizer: segmentation,
     planner: configs/planners/stp3_gru_segmentation.yaml,
     source_options: {path: models/occnet_tiny/model.pt, score_threshold: 0.5}}
# The paired differences (same samples): each representation against boxes for the whole planner,
# its argmin and the noisy inputs; OccNet's occupancy against its ground truth (what the model
# loses) and against the same model's boxes and segmentation (the paper's claim), argmin and
# whole planner.
paired:
  - {row: "Occupancy GT, GRU-refined", versus: "Bbox GT, GRU-refined"}
  - {row: "Occupancy GT (full), GRU-refined", versus: "Bbox GT, GRU-refined"}
  - {row: "Segmentation GT, GRU-refined", versus: "Bbox GT, GRU-refined"}
  - {row: "Occupancy GT", versus: "Bbox GT"}
  - {row: "Occupancy GT (full)", versus: "Bbox GT"}
  - {row: "Segmentation GT", versus: "Bbox GT"}
  - {row: "Bbox GT, lane-keeping", versus: "Bbox GT"}
  - {row: "PDM-like", versus: "Bbox GT"}
  - {row: "Occupancy pred (OccNet)", versus: "Occupancy GT"}
  - {row: "Occupancy pred (OccNet)", versus: "Bbox pred (OccNet)"}
  - {row: "Occupancy pred (OccNet)", versus: "Segmentation pred (OccNet)"}
  - {row: "Occupancy pred (OccNet), GRU-refined", versus: "Occupancy GT, GRU-refined"}
  - {row: "Occupancy pred (OccNet), GRU-refined", versus: "Bbox pred (OccNet), GRU-refined"}
  - {row: "Occupancy pred (OccNet), GRU-refined", versus: "Segmentation pred (OccNet), GRU-refined"}
