# A rule-based anchor in the manner of PDM-Closed (planning/planners/pdm_planner.hpp): the route
# centreline at -1, 0, +1 m x IDM target speeds of 0.2 .. 1.0 of the limit = 15 proposals, rolled out
# with the kinematic bicycle for the BEV stack's 3 s at 0.1 s and scored nuPlan-like on the planner's
# BEV layers (whatever the representation: boxes, occupancy or segmentation). Closed loop only: it
# needs the route centreline. IDM constants: PDM's (accel 1.5, decel 3.0), nuPlan's gap and headway.
planner: pdm_closed
params:
  lateral_offsets_m: [-1.0, 0.0, 1.0]
  speed_fractions: [0.2, 0.4, 0.6, 0.8, 1.0]
  speed_limit_mps: 13.9
  idm: {max_accel: 1.5, comfortable_decel: 3.0, headway_s: 1.5, min_gap_m: 1.0}
  rollout_dt: 0.1
  output_dt: 0.5
  lookahead_min_m: 4.0
  lookahead_time_s: 0.8
  leader_search_m: 60.0
  ttc_s: 0.95
  emergency_decel: 6.0
