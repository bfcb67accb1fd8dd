# The ST-P3 planner for the closed loop: ST-P3's sampler and costs, with every candidate starting at
# the ego's current speed (ST-P3 samples the initial speed of 80% of them, which no controller can
# follow), accelerations of -6 .. 4 m/s^2 (ST-P3's -3 .. 7 cannot stop from 14 m/s within its 3 s
# horizon, and no car accelerates at 7) and a speed-limit term (the plain ST-P3 costs have none, so on an empty road its plans
# accelerate to the sampler's top speed). A command allows the candidates whose own final offset
# gives it (ST-P3's thirds by final offset break down at rest, where every braking candidate ends at
# the same spot and the thirds split them by index). ST-P3's curvature constant 2 / 2.588 stays ST-P3's.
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
      seed: 0
  costs:
    - {name: safety, weight: 1.0, params: {margin_m: 1.0}}
    - {name: headway, weight: 1.0, params: {distance_m: 10.0}}
    - {name: drivable, weight: 5.0}
    - {name: lane_divider, weight: 1.0, params: {radius_m: 1.0}}
    - {name: comfort, weight: 0.1}
    - {name: progress, weight: 0.5}
    - {name: speed_limit, weight: 1.0, params: {limit_mps: 13.9}}
  normalization: {strategy: none, terms: [safety]}
  refiner: {name: none}
  command_selection: final_offset
