# NAVSIM v1's PDM score on logs (pseudo closed loop): `occloop closedloop --config
# configs/experiments/pdms_logs.yaml --dataroot DIR [--version V] [--split S]`. At every key frame
# with a full horizon of log ahead, each row plans once from the logged state (the ego at its logged
# pose, so the observation is the log's), the controller tracks that plan on the bicycle model for
# the planner's 3 s horizon against the logged agents, and the rollout is scored:
#   PDMS@3s = NC x DAC x (5 TTC + 5 EP + 2 C) / 12
# with EP against the PDM-like planner's progress on the same window (NAVSIM: PDM-Closed's
# proposal, over 4 s). The rows are closedloop_logs.yaml's; the summary's score is the PDMS, its
# intervals over scenes. Not here yet: NAVSIM v2's EPDMS terms, and camera sources (OccNet), which
# need the SampleBuilder's observation with the logged images at the key frame.
rows:
  - {name: "Log future", source: gt_boxes, rasterizer: boxes, planner: configs/planners/log_future.yaml}
  - {name: "Bbox GT", source: gt_boxes, rasterizer: boxes, planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Occupancy GT (full)", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Segmentation GT", source: gt_segmentation_occupancy, rasterizer: segmentation,
     planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Bbox GT, lane-keeping", source: gt_boxes, rasterizer: boxes, planner: configs/planners/stp3_lanekeeping.yaml}
  - {name: "Occupancy GT (full), lane-keeping", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/stp3_lanekeeping.yaml}
  - {name: "Segmentation GT, lane-keeping", source: gt_segmentation_occupancy, rasterizer: segmentation,
     planner: configs/planners/stp3_lanekeeping.yaml}
  - {name: "PDM-like", source: gt_boxes, rasterizer: boxes, planner: configs/planners/pdm_closed.yaml}
  - {name: "Constant velocity", source: gt_boxes, rasterizer: boxes, planner: configs/planners/constant_velocity.yaml}
params: {controller: lqr_pid, end_on_collision: false}
scoring: ../scoring/nuplan_closedloop.yaml
logs:
  version: v1.0-synth
  split: synth_val
  mode: pdms
  pdms: {weight_ttc: 5, weight_progress: 5, weight_comfort: 2, progress_threshold_m: 5.0,
         reference_planner: configs/planners/pdm_closed.yaml}
