# A deterministic lattice (speed x acceleration x curvature x curvature rate) with the ST-P3 costs.
planner: sampling
params:
  sampler:
    name: lattice
    lattice:
      speeds: [0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 15.0]
      accelerations: [-3.0, -1.5, 0.0, 1.5, 3.0]
      curvatures: [-0.2, -0.12, -0.06, -0.03, -0.01, 0.0, 0.01, 0.03, 0.06, 0.12, 0.2]
      curvature_rates: [-0.004, 0.0, 0.004]
