# ST-P3's sampling planner made to drive a route in the closed loop: the closed-loop variant's
# sampler (configs/planners/stp3_closedloop.yaml: every candidate at the current speed, -6 .. 4
# m/s^2) and ST-P3's costs, plus three terms of planning/costs/route_cost_terms.cpp that the plain
# ST-P3 costs lack and a route-following planner needs: route_tracking (lateral and heading error
# to the centreline of the lane the route uses), wrong_side (a pose left of that lane: the
# oncoming lanes of a two-way road) and consistency (distance to the previous replan's plan, so
# that the argmin of fresh samples does not jump between replans). Each is 0 without a route or a
# previous plan, so in log replay this planner scores like the closed-loop variant. And candidates
# that start from the ego's current acceleration: 60% ramp from it to their sampled acceleration at
# 3 m/s^3 (the rest jump to it, as ST-P3's, for emergencies), and the comfort term counts the first
# jerk from the current acceleration.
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
      acceleration: [-6.0, 4.0]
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
    - {name: comfort, weight: 0.1, params: {from_ego_acceleration: 1}}
    - {name: progress, weight: 0.5}
    - {name: speed_limit, weight: 1.0, params: {limit_mps: 13.9}}
    - {name: route_tracking, weight: 1.0, params: {lateral_weight: 1.0, heading_weight: 4.0, dead_zone_m: 0.2}}
    - {name: wrong_side, weight: 5.0, params: {lane_half_width_m: 1.6}}
    - {name: consistency, weight: 0.2}
  normalization: {strategy: none, terms: [safety]}
  refiner: {name: none}
  command_selection: final_offset
