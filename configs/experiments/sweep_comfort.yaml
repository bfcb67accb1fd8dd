# What buys the lane-keeping planner nuPlan's comfort (configs/planners/stp3_lanekeeping.yaml): the
# comfort term's weight, and the sampler's strongest deceleration (nuPlan's bound is -4.05 m/s^2;
# the shipped sampler reaches -6), on the library's scenarios with random traffic. Tune on one
# scenario seed, report on another:
#   occloop sweep --config configs/experiments/sweep_comfort.yaml --seed 101 --out results/sweep/comfort_tune
#   occloop sweep --config configs/experiments/sweep_comfort.yaml --seed 202 --out results/sweep/comfort_report
experiment: closedloop_lanekeeping_traffic.yaml
grid:
  costs.comfort.weight: [0.1, 1.0, 5.0]
  sampler.stp3.acceleration: ["[-6.0, 1.5]", "[-4.0, 1.5]"]
scenario_seed: 101
