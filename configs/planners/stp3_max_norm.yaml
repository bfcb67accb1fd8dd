# ST-P3 sampling with the safety term normalized by its largest value on the map, so that box and
# occupancy maps put it on the same [0, 1] scale.
planner: sampling
params:
  normalization: {strategy: max, terms: [safety]}
