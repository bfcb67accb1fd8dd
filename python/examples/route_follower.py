"""A planner written in Python: follows the route's centreline and keeps its distance to what is
ahead on the BEV obstacle layers, with an IDM-like speed law (planner file:
configs/planners/python_route_follower.yaml; `planner: python` in occloop/planning/planners).

plan(planning_input) gets the planner's input as a types.SimpleNamespace (see
python/planner/python_planner.hpp) and returns the horizon's poses, (N, 3) x, y, yaw in the ego
frame. Without a route (log replay) it keeps its heading.
"""
import numpy as np


class RouteFollower:
    def __init__(self, cruise_speed_mps=8.0, max_accel=1.5, comfortable_decel=3.0, headway_s=1.5,
                 min_gap_m=4.0, corridor_half_width_m=1.3, lookahead_m=60.0):
        self.cruise = cruise_speed_mps
        self.max_accel = max_accel
        self.decel = comfortable_decel
        self.headway = headway_s
        self.min_gap = min_gap_m
        self.half_width = corridor_half_width_m
        self.lookahead = lookahead_m

    def plan(self, planning_input):
        steps, dt = planning_input.horizon.steps, planning_input.horizon.dt
        path = self._path(planning_input.route_centreline)
        gap = self._free_distance(planning_input.bev, path)
        s, v = 0.0, max(planning_input.ego.speed, 0.0)
        poses = []
        for _ in range(steps):
            v = max(0.0, v + self._idm_accel(v, gap - s) * dt)
            s += v * dt
            poses.append(self._at(path, s))
        return np.array(poses)

    def _path(self, centreline):
        """The route ahead as (M, 2) points from the ego, or straight ahead without one."""
        ahead = np.asarray(centreline, dtype=float)
        if len(ahead) < 2:
            return np.array([[0.0, 0.0], [self.lookahead, 0.0]])
        nearest = int(np.argmin(np.hypot(ahead[:, 0], ahead[:, 1])))
        return np.vstack([[0.0, 0.0], ahead[nearest:]]) if nearest + 1 < len(ahead) else ahead

    def _at(self, path, s):
        """The pose at arc length s along the path (x, y, yaw), extended along its last segment."""
        seg = np.diff(path, axis=0)
        lengths = np.hypot(seg[:, 0], seg[:, 1])
        cum = np.concatenate([[0.0], np.cumsum(lengths)])
        k = min(int(np.searchsorted(cum, s, side="right")) - 1, len(seg) - 1)
        k = max(k, 0)
        u = (s - cum[k]) / max(lengths[k], 1e-9)
        x, y = path[k] + u * seg[k]
        return x, y, float(np.arctan2(seg[k, 1], seg[k, 0]))

    def _free_distance(self, bev, path):
        """Arc length to the first occupied cell (now) within the corridor along the path."""
        grid, obstacle = bev.grid, bev.obstacle[0]
        for s in np.arange(3.0, self.lookahead, 0.5):
            x, y, yaw = self._at(path, s)
            for offset in np.linspace(-self.half_width, self.half_width, 5):
                px, py = x - offset * np.sin(yaw), y + offset * np.cos(yaw)
                i = int((px - grid["min_x"]) / grid["resolution"])
                j = int((py - grid["min_y"]) / grid["resolution"])
                if 0 <= i < grid["nx"] and 0 <= j < grid["ny"] and obstacle[i, j] > 0.5:
                    return s
        return np.inf

    def _idm_accel(self, v, gap):
        free = 1.0 - (v / self.cruise) ** 4
        if not np.isfinite(gap):
            return self.max_accel * free
        wanted = self.min_gap + v * self.headway + v * v / (2.0 * np.sqrt(self.max_accel * self.decel))
        return max(self.max_accel * (free - (wanted / max(gap, 0.1)) ** 2), -2.0 * self.decel)
