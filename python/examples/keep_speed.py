"""The smallest planner written in Python: keeps the ego's speed and heading for the horizon
(`planner: python` with module python/examples/keep_speed.py, class KeepSpeed). Its time per plan
is what crossing into Python costs (occloop_bench_planning's BM_PlanPython/0)."""
import numpy as np


class KeepSpeed:
    def plan(self, planning_input):
        steps, dt = planning_input.horizon.steps, planning_input.horizon.dt
        x = planning_input.ego.speed * dt * np.arange(1, steps + 1)
        return np.stack([x, np.zeros(steps), np.zeros(steps)], axis=1)
