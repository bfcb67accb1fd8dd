# The smoke suite the tests run against a committed baseline (tests/baselines/regress_smoke/): the
# scenarios tagged `smoke` x the ST-P3 planner on boxes and on the exact occupancy, so that a change
# that makes a shipped planner newly collide fails the tests (a declared expected failure does not).
#   occloop regress scenarios --filter smoke --config configs/experiments/regress_smoke.yaml \
#     --jobs 2 --out results/regress_smoke --update-baseline tests/baselines/regress_smoke
rows:
  - {name: "Bbox GT", source: gt_boxes, rasterizer: boxes, planner: configs/planners/stp3_closedloop.yaml}
  - {name: "Occupancy GT (full)", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: configs/planners/stp3_closedloop.yaml}
params: {replan_rate_hz: 10, controller: lqr_pid, end_on_collision: true}
scoring: ../scoring/nuplan_closedloop.yaml
