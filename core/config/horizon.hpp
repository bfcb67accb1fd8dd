#pragma once
// The planning horizon: a plan is `steps` future poses `dt` apart (ST-P3's 6 x 0.5 s = 3 s,
// reference.md section 5). One spec per experiment (`horizon:`), read by every part of a stack:
// the rasterizer's BEV stack covers t = 0 .. steps x dt, and a planner whose own file says
// otherwise (a sampler's steps, a baseline's dt, PDM's output_dt) is a load error naming both
// places (PlanningStack), never a silent clamp. The defaults of every part are these constants.

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "core/config/domain.hpp"

namespace occloop {

struct Horizon {
  static constexpr int kStp3Steps = 6;
  static constexpr double kStp3Dt = 0.5;  // s: nuScenes' key frames, 2 Hz
  int steps = kStp3Steps;
  double dt = kStp3Dt;
  double seconds() const { return steps * dt; }
  bool operator==(const Horizon& o) const { return steps == o.steps && std::abs(dt - o.dt) < 1e-9; }
  bool operator!=(const Horizon& o) const { return !(*this == o); }
  std::string text() const { return fmt::format("{} x {:g} s", steps, dt); }
  template <class A>
  void visit(A& a) {
    a("steps", steps, Domain::closed(1, 100));
    a("dt", dt, Domain::openClosed(0, 10));
  }
};

}  // namespace occloop
