# nuPlan's log-future planner: the logged ego's future as the plan. The reference row of a loop on
# logs (a closed loop on logs with perfect tracking drives the logged path; the open loop's L2 is
# 0); a SUMO scenario has no log, and the row is reported missing there.
planner: log_future
