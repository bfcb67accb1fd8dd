# What `occloop regress --baseline DIR` counts as a regression of a case (scenario, seed, row)
# against the stored run, beside a case that newly fails or errs.
score_drop: 0.1              # the closed-loop score lower by more than this
route_completion_drop: 0.1   # the route completion lower by more than this
new_collision: true          # an at-fault collision where the baseline had none
