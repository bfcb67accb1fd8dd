#include "planning/planners/pdm_planner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/geometry/box.hpp"
#include "core/geometry/polyline.hpp"

namespace occloop {
namespace {

constexpr double kOccupied = 0.5;  // a BEV cell at or above this is an obstacle
// nuPlan's comfort bounds on the longitudinal acceleration and jerk.
constexpr double kMinLonAccel = -4.05, kMaxLonAccel = 2.40, kMaxLonJerk = 4.13;

// The route centreline moved `offset` m to its left.
std::vector<Eigen::Vector2d> offsetPath(const std::vector<Eigen::Vector2d>& line, double offset) {
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const Eigen::Vector2d d = line[std::min(i + 1, line.size() - 1)] - line[i > 0 ? i - 1 : 0];
    const Eigen::Vector2d n = d.norm() > 1e-9 ? Eigen::Vector2d(-d.y(), d.x()) / d.norm() : Eigen::Vector2d(0, 1);
    out.push_back(line[i] + offset * n);
  }
  return out;
}

float cellValue(const float* layer, const BevGridSpec& g, const Eigen::Vector2d& p) {
  const auto c = g.cellOf(p);
  return c ? layer[g.flatIndex(c->x(), c->y())] : 0.f;
}

bool rectTouches(const float* layer, const BevGridSpec& g, const OrientedRect& r) {
  bool hit = false;
  forEachRectRow(g, r, [&](int j, int i0, int i1) {
    for (int i = i0; i <= i1 && !hit; ++i) hit = layer[g.flatIndex(i, j)] >= kOccupied;
  });
  return hit;
}

// The arc length (from s0) of the first obstacle on the path, across the ego's width; infinity
// when none within `range`.
double firstObstacle(const float* layer, const BevGridSpec& g, const std::vector<Eigen::Vector2d>& path, double s0,
                     double range, double half_width) {
  for (double d = 0.0; d <= range; d += 0.5 * g.resolution) {
    const PolylinePoint p = pointAtArcLength(path, s0 + d);
    const Eigen::Vector2d n(-std::sin(p.heading), std::cos(p.heading));
    for (double w : {-half_width, 0.0, half_width}) {
      if (cellValue(layer, g, p.xy + w * n) >= kOccupied) return d;
    }
  }
  return INFINITY;
}

struct Leader {
  double gap = INFINITY;  // m from the ego's front
  double speed = 0.0;     // m/s along the path
};

Leader leaderOn(const BevLayers& bev, const std::vector<Eigen::Vector2d>& path, const PdmParams& p) {
  const double front = projectOntoPolyline(path, Eigen::Vector2d::Zero()).s + p.footprint.center_ahead_of_rear_axle +
                       0.5 * p.footprint.length;
  const double half_width = 0.5 * p.footprint.width;
  Leader l;
  l.gap = firstObstacle(bev.obstacleLayer(0), bev.grid, path, front, p.leader_search_m, half_width);
  const int k1 = std::min(bev.steps - 1, static_cast<int>(std::lround(1.0 / bev.dt)));
  if (std::isfinite(l.gap) && k1 > 0) {
    const double later = firstObstacle(bev.obstacleLayer(k1), bev.grid, path, front, p.leader_search_m + 20.0, half_width);
    if (std::isfinite(later)) l.speed = std::max(0.0, (later - l.gap) / (k1 * bev.dt));
  }
  return l;
}

struct Rollout {
  std::vector<BicycleState> states;  // every rollout_dt, from t = rollout_dt
  double progress = 0.0;             // m along the centreline
};

double pursuitSteering(const BicycleState& s, const std::vector<Eigen::Vector2d>& path, const PdmParams& p,
                       double wheelbase) {
  const double look = std::max(p.lookahead_min_m, p.lookahead_time_s * s.speed);
  const double at = projectOntoPolyline(path, {s.x, s.y}).s;
  const Eigen::Vector2d target = pointAtArcLength(path, at + look).xy;
  const double alpha = std::atan2(target.y() - s.y, target.x() - s.x) - s.yaw;
  return std::atan2(2.0 * wheelbase * std::sin(alpha), look);
}

}  // namespace

double idmAcceleration(const IdmParams& p, double v, double target, double gap, double lead_speed) {
  const double free = 1.0 - std::pow(v / std::max(target, 0.1), 4);
  if (!std::isfinite(gap)) return p.max_accel * free;
  const double desired =
      p.min_gap_m + std::max(0.0, v * p.headway_s + v * (v - lead_speed) / (2.0 * std::sqrt(p.max_accel * p.comfortable_decel)));
  const double s = std::max(gap, 0.1);
  return p.max_accel * (free - (desired / s) * (desired / s));
}

PdmPlanner::PdmPlanner(PdmParams params) : p_(std::move(params)) {
  if (p_.lateral_offsets_m.empty() || p_.speed_fractions.empty()) {
    throw std::invalid_argument("pdm_closed: give at least one lateral offset and one speed fraction");
  }
  if (!(p_.rollout_dt > 0) || !(p_.output_dt >= p_.rollout_dt)) {
    throw std::invalid_argument("pdm_closed: rollout_dt must be positive and output_dt at least rollout_dt");
  }
}

namespace {

Rollout rollOutProposal(const PlanningInput& in, const std::vector<Eigen::Vector2d>& centre,
                        const std::vector<Eigen::Vector2d>& path, const Leader& lead, double target, const PdmParams& p,
                        const KinematicBicycle& bicycle, double horizon_s) {
  BicycleState s;
  s.speed = in.ego.speed;
  s.acceleration = in.ego.acceleration;
  s.steering = in.ego.steering_angle.value_or(0.0);
  Rollout r;
  const double s0 = projectOntoPolyline(path, Eigen::Vector2d::Zero()).s;
  const int n = static_cast<int>(std::lround(horizon_s / p.rollout_dt));
  for (int k = 0; k < n; ++k) {
    const double t = k * p.rollout_dt;
    const double travelled = projectOntoPolyline(path, {s.x, s.y}).s - s0;
    const double gap = lead.gap + lead.speed * t - travelled;
    BicycleCommand u;
    u.acceleration = idmAcceleration(p.idm, s.speed, target, gap, lead.speed);
    u.steering = pursuitSteering(s, path, p, bicycle.vehicle().wheelbase);
    s = bicycle.step(s, u, p.rollout_dt);
    r.states.push_back(s);
  }
  r.progress = projectOntoPolyline(centre, {s.x, s.y}).s - projectOntoPolyline(centre, Eigen::Vector2d::Zero()).s;
  return r;
}

// The ego's box at a rear-axle state (for its corners).
Box3D footprintBox(const EgoFootprint& fp, const BicycleState& s) {
  Box3D b;
  b.center = Eigen::Vector3d(s.x + fp.center_ahead_of_rear_axle * std::cos(s.yaw),
                             s.y + fp.center_ahead_of_rear_axle * std::sin(s.yaw), 0.0);
  b.size = Eigen::Vector3d(fp.length, fp.width, 1.0);
  b.rotation = quaternionFromYaw(s.yaw);
  return b;
}

struct ProposalScore {
  bool collision_free = true, drivable = true, ttc_ok = true, comfortable = true;
  double progress = 0.0;
};

ProposalScore scoreRollout(const Rollout& r, const PlanningInput& in, const PdmParams& p) {
  ProposalScore sc;
  const BevLayers& bev = in.bev;
  double prev_accel = in.ego.acceleration;
  for (std::size_t k = 0; k < r.states.size(); ++k) {
    const BicycleState& s = r.states[k];
    const double t = (k + 1) * p.rollout_dt;
    const int layer = std::min(bev.steps - 1, static_cast<int>(std::lround(t / bev.dt)));
    sc.collision_free = sc.collision_free && !rectTouches(bev.obstacleLayer(layer), bev.grid, footprintRect(p.footprint, s.x, s.y, s.yaw));
    const int later = std::min(bev.steps - 1, static_cast<int>(std::lround((t + p.ttc_s) / bev.dt)));
    const OrientedRect ahead = footprintRect(p.footprint, s.x, s.y, s.yaw, 0.0, s.speed * p.ttc_s);
    sc.ttc_ok = sc.ttc_ok && !(s.speed > 0.05 && rectTouches(bev.obstacleLayer(later), bev.grid, ahead));
    if (!bev.drivable.empty()) {
      const auto corners = footprintBox(p.footprint, s).bevCorners();
      for (int c = 0; c < 4; ++c) {
        const auto cell = bev.grid.cellOf(corners.col(c));
        sc.drivable = sc.drivable && (!cell || bev.drivable[bev.grid.flatIndex(cell->x(), cell->y())] >= kOccupied);
      }
    }
    const double jerk = (s.acceleration - prev_accel) / p.rollout_dt;
    sc.comfortable = sc.comfortable && s.acceleration >= kMinLonAccel && s.acceleration <= kMaxLonAccel && std::abs(jerk) <= kMaxLonJerk;
    prev_accel = s.acceleration;
  }
  sc.progress = r.progress;
  return sc;
}

int outputEvery(const PdmParams& p) { return std::max(1, static_cast<int>(std::lround(p.output_dt / p.rollout_dt))); }

Trajectory sampled(const Rollout& r, const PdmParams& p) {
  Trajectory t;
  const int every = outputEvery(p);
  for (std::size_t k = every - 1; k < r.states.size(); k += every) {
    const BicycleState& s = r.states[k];
    t.points.push_back({(k + 1) * p.rollout_dt, s.x, s.y, s.yaw, s.speed});
  }
  return t;
}

}  // namespace

void PdmPlanner::checkHorizon(const Horizon& horizon) const {
  if (std::abs(p_.output_dt - horizon.dt) < 1e-9) return;  // its poses cover the BEV stack's horizon
  throw std::invalid_argument(fmt::format("params.output_dt {:g} s is not the horizon's dt ({})", p_.output_dt, horizon.text()));
}

Plan PdmPlanner::plan(const PlanningInput& in) const {
  in.validate();
  if (in.route_centreline.size() < 2) {
    throw std::invalid_argument("pdm_closed: the input has no route centreline (it plans along a route: closed loop only)");
  }
  const double horizon = in.bev.dt * (in.bev.steps - 1);
  Plan plan;
  plan.costs.terms = {"no_collision", "drivable", "progress", "time_to_collision", "comfort"};
  plan.costs.values.assign(plan.costs.terms.size(), {});
  std::vector<Rollout> rollouts;
  std::vector<ProposalScore> scores;
  for (double offset : p_.lateral_offsets_m) {
    const auto path = offsetPath(in.route_centreline, offset);
    const Leader lead = leaderOn(in.bev, path, p_);  // one per path, whatever the target speed
    for (double f : p_.speed_fractions) {
      rollouts.push_back(rollOutProposal(in, in.route_centreline, path, lead, f * p_.speed_limit_mps, p_, bicycle_, horizon));
      scores.push_back(scoreRollout(rollouts.back(), in, p_));
    }
  }
  double best_progress = 1e-6;
  for (const auto& s : scores) best_progress = std::max(best_progress, s.progress);
  plan.candidates.steps = static_cast<int>(rollouts[0].states.size()) / outputEvery(p_);
  plan.candidates.dt = p_.output_dt;
  float best = INFINITY;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    const ProposalScore& s = scores[i];
    const double progress = std::clamp(s.progress / best_progress, 0.0, 1.0);
    const double mult = (s.collision_free ? 1.0 : 0.0) * (s.drivable ? 1.0 : 0.0);
    const double score = mult * (5.0 * progress + 5.0 * (s.ttc_ok ? 1.0 : 0.0) + 2.0 * (s.comfortable ? 1.0 : 0.0)) / 12.0;
    const float values[] = {s.collision_free ? 1.f : 0.f, s.drivable ? 1.f : 0.f, static_cast<float>(progress),
                            s.ttc_ok ? 1.f : 0.f, s.comfortable ? 1.f : 0.f};
    for (std::size_t t = 0; t < plan.costs.terms.size(); ++t) plan.costs.values[t].push_back(values[t]);
    plan.costs.total.push_back(static_cast<float>(1.0 - score));  // a cost: lower is better
    plan.candidates.append(sampled(rollouts[i], p_), static_cast<float>(in.ego.speed));
    plan.allowed.push_back(static_cast<int>(i));
    ++plan.costs.scored;
    if (mult > 0 && plan.costs.total.back() < best) {
      best = plan.costs.total.back();
      plan.chosen = static_cast<int>(i);
    }
  }
  if (plan.chosen >= 0) {
    plan.trajectory = plan.selected = plan.candidates.trajectory(plan.chosen);
    return plan;
  }
  // Every proposal collides or leaves the road: brake (PDM's emergency brake), along the centreline.
  plan.trajectory = plan.selected = rollOut(in.ego.speed, -std::abs(p_.emergency_decel), 0.0, plan.candidates.steps, p_.output_dt);
  return plan;
}

}  // namespace occloop
