# ST-P3 sampling with the Ceres smoother as refinement.
planner: sampling
params:
  refiner:
    name: ceres
    ceres: {stay_weight: 1.0, jerk_weight: 0.5, curvature_weight: 2.0, safety_weight: 5.0, max_iterations: 50}
