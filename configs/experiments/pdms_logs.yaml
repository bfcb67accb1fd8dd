# NAVSIM's PDM score on logs (pseudo closed loop): `occloop closedloop --config
# configs/experiments/pdms_logs.yaml --dataroot DIR [--version V] [--split S]`. At every key frame
# with a full horizon of log ahead, each row plans once from the logged state (the ego at its logged
# pose, so the observation is the log's: rows reading cameras, e.g. OccNet, or predictions by sample
# token get the key frame's own sample), the controller tracks that plan on the bicycle model for
# the planner's 3 s horizon against the logged agents, and the rollout is scored:
#   PDMS@3s = NC x DAC x (5 TTC + 5 EP + 2 C) / 12                      (the results' score)
#   EPDMS   = NC x DAC x DDC x (5 EP + 5 TTC + 2 LK + 2 HC + 2 EC) / 16   (NAVSIM v2, beside it)
# with EP against the PDM-like planner's progress on the same window (NAVSIM: PDM-Closed's
# proposal, over 4 s) and v2's terms as sim/closedloop/pdm_score.hpp defines them (its constants
# under pdms.v2). The rows are closedloop_logs.yaml's; the summary's score is the PDMS, its
# intervals over scenes. `occloop openloop --pdms configs/experiments/pdms_logs.yaml` scores an
# open-loop experiment's own rows with these constants.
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
  pdms:
    weight_ttc: 5
    weight_progress: 5
    weight_comfort: 2
    progress_threshold_m: 5.0
    reference_planner: configs/planners/pdm_closed.yaml
    human_planner: configs/planners/log_future.yaml  # the logged driver's rollout (the human filter)
    v2: {weight_lane_keeping: 2, weight_history_comfort: 2, weight_extended_comfort: 2,
         direction_window_s: 1.0, direction_ok_m: 2.0, direction_max_m: 6.0, lane_keeping_m: 0.5, lane_keeping_s: 2.0,
         history_s: 1.5, previous_max_s: 0.55, max_accel_rms: 0.7, max_jerk_rms: 0.5, max_yaw_rate_rms: 0.1,
         max_yaw_accel_rms: 0.1, human_filter: true}
