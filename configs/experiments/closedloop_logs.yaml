# nuPlan's non-reactive closed loop on logs: `occloop closedloop --config
# configs/experiments/closedloop_logs.yaml --dataroot DIR [--version V] [--split S]`. Every scene
# of the split is an episode (logs.window_s > 0 cuts it into windows): the ego starts at its logged
# pose and speed, replans at 2 Hz from what it observes at its simulated pose (GT boxes of the
# logged agents, interpolated between key frames, and the map expansion's layers), the controller
# tracks the plan on the bicycle model, and every agent follows the log whatever the ego does. The
# route is the logged ego path: progress is measured against the logged ego's. Rows whose source
# needs cameras or the exact occupancy at the simulated pose are reported missing with the reason.
# Defaults chosen here: 10 Hz replanning (at 2 Hz the lqr_pid tracker leaves the logged path on the
# logs' fast turns: the log-future row had 3 at-fault collisions in 10 scenes at 2 Hz, 0 at 10 Hz),
# whole scenes, the default set's validation split.
rows:
  - {name: "Log future", source: gt_boxes, rasterizer: boxes, planner: configs/planners/log_future.yaml}
  # The rows of the main job's open-loop comparison by name (its ranks against these):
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
params: {replan_rate_hz: 10, controller: lqr_pid, end_on_collision: true}
scoring: ../scoring/nuplan_closedloop.yaml
logs: {version: v1.0-synth, split: synth_val, window_s: 0}
