# ST-P3's sampling planner made to drive a route in the closed loop: the closed-loop variant's
# sampler (configs/planners/stp3_closedloop.yaml: every candidate at the current speed) and ST-P3's
# costs, plus what a route-following sampling planner needs (planning/costs/route_cost_terms.cpp):
# route_tracking (lateral and heading error to the centreline of the lane the route uses),
# wrong_side (a pose left of that lane: the oncoming lanes of a two-way road), consistency
# (distance to the previous replan's plan, so that the argmin of fresh samples does not jump
# between replans) and stopping (obstacles within the stopping distance at 2.5 m/s^2 beyond the
# last pose, so that it brakes early and softly for what it sees past its 3 s horizon); the first
# three are 0 without a route or a previous plan. Candidates start from the ego's current
# acceleration: 60% ramp from it to their sampled acceleration at 3 m/s^3 (the rest jump to it, as
# ST-P3's, for emergencies), accelerations reach 1.5 m/s^2 at most (the controller overshoots by
# ~0.3; nuPlan's comfort bound is 2.4), and the comfort term counts the first jerk from the
# current acceleration. A first setting, tried on six scenarios of the library; not yet swept.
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
      ramped_fraction: 0.6
      acceleration_jerk: 3.0
      seed: 0
  costs:
    - {name: safety, weight: 1.0, params: {margin_m: 1.0}}
    - {name: headway, weight: 1.0, params: {distance_m: 10.0}}
    - {name: drivable, weight: 5.0}
    - {name: lane_divider, weight: 1.0, params: {radius_m: 1.0}}
    - {name: comfort, weight: 0.1, params: {from_ego_acceleration: 1, max_longitudinal_accel: 2.0}}
    - {name: progress, weight: 0.5}
    - {name: speed_limit, weight: 1.0, params: {limit_mps: 13.9}}
    - {name: route_tracking, weight: 1.0, params: {lateral_weight: 1.0, heading_weight: 4.0, dead_zone_m: 0.2}}
    - {name: wrong_side, weight: 5.0, params: {lane_half_width_m: 1.6}}
    - {name: consistency, weight: 0.2}
    - {name: stopping, weight: 2.0, params: {decel_mps2: 2.5}}
  normalization: {strategy: none, terms: [safety]}
  refiner: {name: none}
  command_selection: final_offset
