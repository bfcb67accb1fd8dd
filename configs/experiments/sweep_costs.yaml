# A small cost-weight sweep on box and full-occupancy inputs: safety weight and headway distance,
# plus two hand-picked variants.
experiment: compare.yaml
rows: ["Bbox GT", "Occupancy GT (full)"]
grid:
  costs.safety.weight: [0.5, 1.0, 2.0]
  costs.headway.params.distance_m: [5.0, 10.0]
list:
  - {name: "progress weight 0.3", set: {costs.progress.weight: 0.3}}
  - {name: "ceres refinement", set: {refiner.name: ceres}}
