# ST-P3 sampling plus a speed-limit term (50 km/h): the plain ST-P3 costs have none, so plans on
# empty roads accelerate to the sampler's top speed.
planner: sampling
params:
  costs:
    - {name: safety, weight: 1.0}
    - {name: headway, weight: 1.0}
    - {name: drivable, weight: 5.0}
    - {name: lane_divider, weight: 1.0}
    - {name: comfort, weight: 0.1}
    - {name: progress, weight: 0.5}
    - {name: speed_limit, weight: 1.0, params: {limit_mps: 13.9}}
