# The lane-keeping ST-P3 planner on the exact occupancy in the library's scenarios with random
# traffic (each run's seed decides the traffic): what sweep_lanekeeping.yaml varies the new terms'
# weights on, tuned with one scenario seed and reported with others.
rows:
  - {name: "Occupancy GT (full), lane-keeping", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/stp3_lanekeeping.yaml}
scenarios:
  - ../../scenarios/grid_traffic.yaml
  - ../../scenarios/dense_grid.yaml
  - ../../scenarios/spider_traffic.yaml
  - ../../scenarios/crane_boom_traffic.yaml
  - ../../scenarios/crosswalk_pedestrians.yaml
  - ../../scenarios/motorway_merge.yaml
  - ../../scenarios/bologna_pasubio.yaml
  - ../../scenarios/bologna_joined.yaml
params: {replan_rate_hz: 10, controller: lqr_pid, end_on_collision: true}
scoring: ../scoring/nuplan_closedloop.yaml
bootstrap: 1000
seed: 0
