# Baseline: brake to a stop.
planner: stop
params: {deceleration: 3.0}
