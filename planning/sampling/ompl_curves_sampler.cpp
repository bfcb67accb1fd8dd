// Candidates from OMPL's Dubins / Reeds-Shepp curves to goal poses sampled on the drivable area.

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>

#include <cmath>
#include <memory>
#include <stdexcept>

#include "planning/sampling/trajectory_sampler.hpp"

namespace occloop {
namespace {

namespace ob = ompl::base;

class OmplCurvesSampler : public TrajectorySampler {
 public:
  explicit OmplCurvesSampler(OmplCurvesSamplerParams p) : p_(std::move(p)) {
    if (p_.turning_radius <= 0) throw std::invalid_argument("ompl_curves sampler: turning_radius must be positive");
    checkCandidateCount("ompl_curves", {{"goal_distances", p_.goal_distances.size()},
                                        {"goal_lateral_offsets", p_.goal_lateral_offsets.size()},
                                        {"goal_headings", p_.goal_headings.size()},
                                        {"speeds (+ the current)", p_.speeds.size() + 1},
                                        {"accelerations", p_.accelerations.size()}});
    if (p_.curve == "dubins") {
      space_ = std::make_shared<ob::DubinsStateSpace>(p_.turning_radius);
    } else {
      space_ = std::make_shared<ob::ReedsSheppStateSpace>(p_.turning_radius);
    }
  }
  std::string name() const override { return "ompl_curves"; }
  Horizon horizon() const override { return {p_.steps, p_.dt}; }

  CandidateSet sample(const PlanningInput& input) const override {
    CandidateSet out;
    out.steps = p_.steps;
    out.dt = p_.dt;
    ob::ScopedState<ob::SE2StateSpace> start(space_), goal(space_), state(space_);
    start->setXY(0.0, 0.0);
    start->setYaw(0.0);
    const BevGridSpec& g = input.bev.grid;
    std::vector<double> speeds = p_.speeds;
    speeds.push_back(std::max(0.0, input.ego.speed));
    for (double dist : p_.goal_distances) {
      for (double lat : p_.goal_lateral_offsets) {
        // Goals must lie on the drivable area (where the BEV says so).
        const auto cell = g.cellOf({dist, lat});
        if (!cell || input.bev.drivable[g.flatIndex(cell->x(), cell->y())] < 0.5f) continue;
        for (double dyaw : p_.goal_headings) {
          goal->setXY(dist, lat);
          goal->setYaw(dyaw);
          const double length = space_->distance(start.get(), goal.get());
          if (!std::isfinite(length) || length <= 0) continue;
          for (double v0 : speeds) {
            for (double a : p_.accelerations) appendAlongCurve(start, goal, length, v0, a, state, out);
          }
        }
      }
    }
    if (out.size() == 0) {
      // No drivable goal at all: keep one straight candidate per speed so the planner can still act.
      for (double v0 : speeds) appendCurvatureProfileCandidate(v0, 0.0, 0.0, 0.0, p_.steps, p_.dt, out);
    }
    return out;
  }

 private:
  void appendAlongCurve(const ob::ScopedState<ob::SE2StateSpace>& start, const ob::ScopedState<ob::SE2StateSpace>& goal,
                        double length, double v0, double accel, ob::ScopedState<ob::SE2StateSpace>& state,
                        CandidateSet& out) const {
    const double v_start = std::max(0.0, v0);
    const double t_stop = accel < 0 ? v_start / -accel : std::numeric_limits<double>::infinity();
    double prev_x = 0, prev_y = 0;
    for (int k = 0; k < p_.steps; ++k) {
      const double t = std::min((k + 1) * p_.dt, t_stop);
      const double s = v_start * t + 0.5 * accel * t * t;
      double x, y, yaw;
      if (s <= length) {
        space_->interpolate(start.get(), goal.get(), s / length, state.get());
        x = state->getX();
        y = state->getY();
        yaw = state->getYaw();
      } else {
        // Past the goal: continue straight along the goal heading.
        const double extra = s - length;
        x = goal->getX() + extra * std::cos(goal->getYaw());
        y = goal->getY() + extra * std::sin(goal->getYaw());
        yaw = goal->getYaw();
      }
      out.x.push_back(static_cast<float>(x));
      out.y.push_back(static_cast<float>(y));
      out.yaw.push_back(static_cast<float>(yaw));
      out.v.push_back(static_cast<float>(std::hypot(x - prev_x, y - prev_y) / p_.dt));
      prev_x = x;
      prev_y = y;
    }
    out.initial_speed.push_back(static_cast<float>(v_start));
  }

  OmplCurvesSamplerParams p_;
  std::shared_ptr<ob::SE2StateSpace> space_;
};

}  // namespace

std::unique_ptr<TrajectorySampler> makeOmplCurvesSampler(const OmplCurvesSamplerParams& params) {
  return std::make_unique<OmplCurvesSampler>(params);
}

}  // namespace occloop
