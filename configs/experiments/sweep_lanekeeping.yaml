# The lane-keeping planner's new cost terms ablated (configs/planners/stp3_lanekeeping.yaml): the
# route-tracking and consistency weights on a grid, and each of wrong_side and stopping switched
# off, on the library's scenarios with random traffic. Tune on one scenario seed, report on others
# (the traffic differs by seed), so that a weight is not fitted to the runs it is graded on:
#   occloop sweep --config configs/experiments/sweep_lanekeeping.yaml --seed 101 --out results/sweep/lanekeeping_tune
#   occloop sweep --config configs/experiments/sweep_lanekeeping.yaml --seed 202 --out results/sweep/lanekeeping_report
experiment: closedloop_lanekeeping_traffic.yaml
grid:
  costs.route_tracking.weight: [0.5, 1.0, 2.0]
  costs.consistency.weight: [0.0, 0.2, 1.0]
list:
  - {name: "no wrong_side", set: {costs.wrong_side.weight: 0.0}}
  - {name: "no stopping", set: {costs.stopping.weight: 0.0}}
scenario_seed: 101
