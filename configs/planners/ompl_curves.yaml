# Dubins curves (OMPL) to goals on the drivable area, scored with the ST-P3 costs.
planner: ompl_curves
params:
  sampler:
    name: ompl_curves
    ompl_curves:
      curve: dubins
      turning_radius: 6.0
