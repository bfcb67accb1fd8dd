# A closed-loop cost ablation: the safety margin and the headway distance of the ST-P3 planner on
# boxes and on the exact occupancy, each variant driving the scenarios of the closed-loop
# experiment (variants x rows x scenarios). `occloop sweep` tells a closed-loop experiment by its
# `scenarios`; the table has the score, progress and at-fault episodes per variant and row.
#   occloop sweep --config configs/experiments/sweep_closedloop.yaml --jobs 2
experiment: closedloop_default.yaml
rows: ["Bbox GT", "Occupancy GT (full)"]
grid:
  costs.safety.params.margin_m: [0.5, 1.0, 2.0]
list:
  - {name: "headway 5 m", set: {costs.headway.params.distance_m: 5.0}}
