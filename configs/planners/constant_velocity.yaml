# Baseline: keep the current speed and yaw rate.
planner: constant_velocity
