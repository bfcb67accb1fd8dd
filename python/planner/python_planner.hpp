#pragma once
// The `python` planner: a planner written in Python, named from a planner file like any other.
//
//   planner: python
//   params:
//     module: python/examples/route_follower.py  # a .py file (beside the planner file, else from
//                                                # the working folder) or an importable module name
//     class: RouteFollower                       # constructed once: RouteFollower(**options)
//     options: {cruise_speed_mps: 8.0}           # any YAML mapping, as Python values
//     needs_route_centreline: true               # the loops that give no route refuse the row
//
// Without params it is the example, python/examples/route_follower.py's RouteFollower.
//
// Each plan() hands the class's plan(planning_input) a types.SimpleNamespace: ego (speed,
// acceleration, yaw_rate, steering_angle), command ("left" | "forward" | "right"), target ((x, y)
// or None), horizon (steps, dt), bev (obstacle [step, x cell, y cell], drivable and lane_divider
// [x cell, y cell] float32 arrays, grid, dt), boxes (center, size, yaw, velocity columns,
// category, token, instance), route_centreline (N, 2), previous_plan and expert_future (N, 3: t, x,
// y), all in the ego frame, as numpy copies the planner may keep. It returns the horizon's poses as an (N, 3)
// array of x, y, yaw (t = dt .. N dt, v from the spacing) or (N, 5) of t, x, y, yaw, v.
//
// The `occloop` binary starts an interpreter (Debian's libpython, with its numpy) the first time a
// python planner is built; inside the Python module the running one is used. A Python exception
// becomes a std::runtime_error with its message and the class's name; a malformed input is refused
// (std::invalid_argument) before Python sees it, and a malformed output after.

namespace occloop {

void registerPythonPlanner();

}  // namespace occloop
