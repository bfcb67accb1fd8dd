#include "planning/core/planning_input.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "planning/core/trajectory.hpp"

namespace occloop {

BevLayers BevLayers::empty(const BevGridSpec& grid, int steps, double dt) {
  BevLayers b;
  b.grid = grid;
  b.steps = steps;
  b.dt = dt;
  b.obstacle.assign(static_cast<std::size_t>(steps * grid.numCells()), 0.f);
  b.drivable.assign(static_cast<std::size_t>(grid.numCells()), 1.f);
  b.lane_divider.assign(static_cast<std::size_t>(grid.numCells()), 0.f);
  return b;
}

void BevLayers::validate() const {
  const auto n = static_cast<std::size_t>(cells());
  if (steps < 1) throw std::invalid_argument("bev.steps must be at least 1");
  if (obstacle.size() != n * steps) {
    throw std::invalid_argument("bev.obstacle has " + std::to_string(obstacle.size()) + " values, expected " +
                                std::to_string(n * steps) + " (steps x cells)");
  }
  if (drivable.size() != n) throw std::invalid_argument("bev.drivable size does not match the grid");
  if (lane_divider.size() != n) throw std::invalid_argument("bev.lane_divider size does not match the grid");
}

void PlanningInput::validate() const {
  auto check = [](double v, const char* name) {
    if (!std::isfinite(v)) throw std::invalid_argument(std::string("planning input: ") + name + " is not finite");
  };
  check(ego.speed, "ego.speed");
  check(ego.acceleration, "ego.acceleration");
  check(ego.yaw_rate, "ego.yaw_rate");
  if (ego.steering_angle) check(*ego.steering_angle, "ego.steering_angle");
  if (target) {
    check(target->x(), "target.x");
    check(target->y(), "target.y");
  }
  bev.validate();
}

bool Trajectory::allFinite() const {
  for (const auto& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.yaw) || !std::isfinite(p.v)) return false;
  }
  return true;
}

Trajectory CandidateSet::trajectory(int c) const {
  Trajectory t;
  for (int k = 0; k < steps; ++k) {
    const int i = index(c, k);
    t.points.push_back({(k + 1) * dt, x[i], y[i], yaw[i], v[i]});
  }
  return t;
}

void CandidateSet::append(const Trajectory& t, float v0) {
  if (static_cast<int>(t.size()) != steps) throw std::invalid_argument("CandidateSet::append: wrong number of poses");
  for (const auto& p : t.points) {
    x.push_back(static_cast<float>(p.x));
    y.push_back(static_cast<float>(p.y));
    yaw.push_back(static_cast<float>(p.yaw));
    v.push_back(static_cast<float>(p.v));
  }
  initial_speed.push_back(v0);
}

CandidateSet CandidateSet::subset(const std::vector<int>& ids) const {
  CandidateSet s;
  s.steps = steps;
  s.dt = dt;
  s.resize(static_cast<int>(ids.size()));
  for (std::size_t j = 0; j < ids.size(); ++j) {
    s.initial_speed[j] = initial_speed.at(ids[j]);
    const std::size_t from = static_cast<std::size_t>(index(ids[j], 0)), to = j * steps;
    std::copy_n(x.begin() + from, steps, s.x.begin() + to);
    std::copy_n(y.begin() + from, steps, s.y.begin() + to);
    std::copy_n(yaw.begin() + from, steps, s.yaw.begin() + to);
    std::copy_n(v.begin() + from, steps, s.v.begin() + to);
  }
  return s;
}

}  // namespace occloop
