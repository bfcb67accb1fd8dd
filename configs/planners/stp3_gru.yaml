# The ST-P3 planner with its GRU refiner, as trained by `occloop train-gru` (configs/experiments/train_gru.yaml)
# into results/train_gru/gru.pt; the main job trains it before the comparison.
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
      acceleration: [-3.0, 7.0]
      speed: [0.0, 15.0]
      current_speed_fraction: 0.2
      seed: 0
  # footprint: the ego of configs/vehicle/nuscenes_ego.yaml unless given here
  costs:
    - {name: safety, weight: 1.0, params: {margin_m: 1.0}}
    - {name: headway, weight: 1.0, params: {distance_m: 10.0}}
    - {name: drivable, weight: 5.0}
    - {name: lane_divider, weight: 1.0, params: {radius_m: 1.0}}
    - {name: comfort, weight: 0.1}
    - {name: progress, weight: 0.5}
  normalization: {strategy: none, terms: [safety]}
  refiner: {name: gru, checkpoint: results/train_gru/gru.pt}
