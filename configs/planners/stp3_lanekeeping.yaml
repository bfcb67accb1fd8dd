# ST-P3's sampling planner made to drive a route in the closed loop: the closed-loop variant's
# sampler (configs/planners/stp3_closedloop.yaml: every candidate at the current speed) and ST-P3's
# costs, plus what a route-following sampling planner needs (planning/costs/route_cost_terms.cpp):
# route_tracking (lateral and heading error to the centreline of the lane the route uses),
# wrong_side (a pose left of that lane: the oncoming lanes of a two-way road), curve_speed (faster
# than the route's curves ahead allow at 2.5 m/s^2 of lateral acceleration, braking to them at
# 2 m/s^2), consistency (distance to the previous replan's plan, so that the argmin of fresh
# samples does not jump between replans) and stopping (obstacles within the stopping distance at
# 2.5 m/s^2 ahead of every pose, each with the obstacles of its time, so that it brakes early and
# softly for what it sees; weight 2); the route terms are 0 without a route or a previous plan.
# Candidates: ST-P3's 1800 lines, circles and clothoids plus 360 along the route (route_fraction
# 0.2: the route's lane with a lateral offset blended in, the only candidates that follow a
# junction's turn), every one of them starting from the ego's current acceleration and ramping to
# its own at 3 m/s^3; accelerations reach 1.5 m/s^2 at most (the controller overshoots by ~0.3;
# nuPlan's comfort bound is 2.4), and the comfort term (weight 0.5: five times ST-P3's, which the
# early braking affords) counts the first jerk from the current acceleration. Chosen on the
# regression library (scenarios/); configs/experiments/sweep_route_candidates.yaml and
# sweep_stopping_comfort.yaml measure each choice on scenario seeds it never saw.
planner: sampling
params:
  sampler:
    name: stp3
    stp3:
      num_samples: 1800
      straight_fraction: 0.2
      circle_fraction: 0.2
      mirror_fraction: 0.5
      clothoid_scale: [6.0, 80.0]
      acceleration: [-6.0, 1.5]
      speed: [0.0, 15.0]
      current_speed_fraction: 1.0
      ramped_fraction: 1.0
      acceleration_jerk: 3.0
      route_fraction: 0.2
      seed: 0
  costs:
    - {name: safety, weight: 1.0, params: {margin_m: 1.0}}
    - {name: headway, weight: 1.0, params: {distance_m: 10.0}}
    - {name: drivable, weight: 5.0}
    - {name: lane_divider, weight: 1.0, params: {radius_m: 1.0}}
    - {name: comfort, weight: 0.5, params: {from_ego_acceleration: 1, max_longitudinal_accel: 2.0}}
    - {name: progress, weight: 0.5}
    - {name: speed_limit, weight: 1.0, params: {limit_mps: 13.9}}
    - {name: route_tracking, weight: 1.0, params: {lateral_weight: 1.0, heading_weight: 4.0, dead_zone_m: 0.2}}
    - {name: wrong_side, weight: 5.0, params: {lane_half_width_m: 1.6}}
    - {name: curve_speed, weight: 5.0, params: {lateral_accel_mps2: 2.5, decel_mps2: 2.0}}
    - {name: consistency, weight: 0.2}
    - {name: stopping, weight: 2.0, params: {decel_mps2: 2.5, every_pose: 1}}
  normalization: {strategy: none, terms: [safety]}
  refiner: {name: none}
  command_selection: final_offset
  # Branch and bound: the three terms that read the obstacle layers scored only on the candidates
  # whose other terms leave them a chance; the same plan as scoring every candidate (PruningSpec in
  # planning/planners/planner.hpp). drivable and lane_divider are not pruned: one pass gives both
  # for every candidate, and on occupancy the chosen plan's lane_divider cost (about 6, its
  # footprint near a painted line) would loosen the bound so far that nearly all are scored.
  pruning: {terms: [safety, headway, stopping]}
