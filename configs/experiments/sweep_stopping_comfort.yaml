# What the lane-keeping planner's stopping and comfort terms buy (configs/planners/stp3_lanekeeping.yaml:
# stopping at every pose with weight 2, comfort weight 0.5; before: stopping at the last pose only
# with weight 8, comfort 0.1): the stopping term at every pose or the last, its weight, and the
# comfort weight 0.1, 0.5 or 1 (12 variants; 0.5 came later, when weight 1 stalled at a red light),
# on the library's scenarios with random traffic. The setting was chosen on the regression
# library's own seeds; these runs use scenario seeds that choice never saw:
#   occloop sweep --config configs/experiments/sweep_stopping_comfort.yaml --seed 202 --out results/sweep/stopping_comfort_202
#   occloop sweep --config configs/experiments/sweep_stopping_comfort.yaml --seed 303 --out results/sweep/stopping_comfort_303
experiment: closedloop_lanekeeping_traffic.yaml
grid:
  costs.stopping.params.every_pose: [0, 1]
  costs.stopping.weight: [2.0, 8.0]
  costs.comfort.weight: [0.1, 0.5, 1.0]
scenario_seed: 202
