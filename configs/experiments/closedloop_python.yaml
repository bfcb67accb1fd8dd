# A planner written in Python (configs/planners/python_route_follower.yaml: the route's centreline
# at an IDM speed behind what the BEV obstacle layer shows) on boxes and on the exact occupancy,
# beside the C++ planners of the main job's closed loop, on its four scenarios.
#   occloop closedloop --config configs/experiments/closedloop_python.yaml --out results/closedloop_python
rows:
  - {name: "Python route follower (boxes)", source: gt_boxes, rasterizer: boxes,
     planner: configs/planners/python_route_follower.yaml}
  - {name: "Python route follower (occupancy)", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/python_route_follower.yaml}
  - {name: "Bbox GT, lane-keeping", source: gt_boxes, rasterizer: boxes, planner: configs/planners/stp3_lanekeeping.yaml}
  - {name: "PDM-Closed-like (occupancy)", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/pdm_closed.yaml}
scenarios:
  - ../../scenarios/stopped_vehicle.yaml
  - ../../scenarios/protruding_load.yaml
  - ../../scenarios/grid_traffic.yaml
  - ../../scenarios/red_light.yaml
params: {replan_rate_hz: 10, controller: lqr_pid, end_on_collision: true}
scoring: ../scoring/nuplan_closedloop.yaml
bootstrap: 1000
seed: 0
