# A planner written in Python (python/examples/route_follower.py): the route's centreline at an
# IDM speed behind what the BEV obstacle layer shows ahead. `planner: python` runs any class with
# plan(planning_input) -> poses (python/planner/python_planner.hpp).
planner: python
params:
  module: ../../python/examples/route_follower.py
  class: RouteFollower
  needs_route_centreline: true
  options: {cruise_speed_mps: 8.0, max_accel: 1.5, comfortable_decel: 3.0, headway_s: 1.5, min_gap_m: 4.0}
