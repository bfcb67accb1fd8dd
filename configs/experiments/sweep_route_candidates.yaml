# What each of the lane-keeping planner's choices buys (configs/planners/stp3_lanekeeping.yaml): the
# candidates along the route (sampler.stp3.route_fraction 0.2; 0 = ST-P3's curves only), the
# curve_speed term, the stopping term's weight and candidates that all ramp from the ego's
# acceleration (1.0; 0.6 before), each on or off (16 variants), on the library's scenarios with
# random traffic. The setting was chosen on the regression library's own seeds; these runs use
# scenario seeds that choice never saw:
#   occloop sweep --config configs/experiments/sweep_route_candidates.yaml --seed 202 --out results/sweep/route_candidates_202
#   occloop sweep --config configs/experiments/sweep_route_candidates.yaml --seed 303 --out results/sweep/route_candidates_303
experiment: closedloop_lanekeeping_traffic.yaml
grid:
  sampler.stp3.route_fraction: [0.0, 0.2]
  costs.curve_speed.weight: [0.0, 5.0]
  costs.stopping.weight: [2.0, 8.0]
  sampler.stp3.ramped_fraction: [0.6, 1.0]
scenario_seed: 202
