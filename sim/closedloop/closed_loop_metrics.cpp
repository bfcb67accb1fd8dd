#include "sim/closedloop/closed_loop_metrics.hpp"

#include "core/math/savitzky_golay.hpp"

#include <algorithm>
#include <cmath>

#include "core/vehicle/vehicle_params.hpp"

namespace occloop {
namespace {

// Separating axis test of two convex quadrilaterals (corners in order).
bool quadsOverlap(const Eigen::Matrix<double, 2, 4>& a, const Eigen::Matrix<double, 2, 4>& b) {
  for (const auto* q : {&a, &b}) {
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d edge = q->col((i + 1) % 4) - q->col(i);
      const Eigen::Vector2d axis(-edge.y(), edge.x());
      double amin = INFINITY, amax = -INFINITY, bmin = INFINITY, bmax = -INFINITY;
      for (int k = 0; k < 4; ++k) {
        const double pa = axis.dot(a.col(k)), pb = axis.dot(b.col(k));
        amin = std::min(amin, pa);
        amax = std::max(amax, pa);
        bmin = std::min(bmin, pb);
        bmax = std::max(bmax, pb);
      }
      if (amax < bmin || bmax < amin) return false;
    }
  }
  return true;
}

HitKind kindOf(const std::string& category) {
  if (category.rfind("human", 0) == 0 || category.find("bicycle") != std::string::npos ||
      category.find("motorcycle") != std::string::npos) {
    return HitKind::Vru;
  }
  return category.rfind("vehicle", 0) == 0 ? HitKind::Vehicle : HitKind::Static;
}

// nuPlan's at-fault rule on where the contact lies relative to the ego (see the header).
bool atFault(const StepState& step, const Eigen::Vector3d& contact, double object_speed) {
  if (step.ego.speed < 0.05) return false;  // STOPPED_EGO
  if (object_speed < 0.05) return true;     // STOPPED_TRACK
  const Box3D ego = egoBox(step.ego);
  const Eigen::Vector2d dir(std::cos(step.ego.yaw), std::sin(step.ego.yaw));
  const double along = dir.dot((contact - ego.center).head<2>());
  if (along > 0.5 * ego.length()) return true;    // ACTIVE_FRONT
  if (along < -0.5 * ego.length()) return false;  // ACTIVE_REAR
  return std::abs(step.lateral_offset_m) > 1.0;   // ACTIVE_LATERAL: at fault when changing lanes
}

Box3D moved(const Box3D& b, const Eigen::Vector3d& velocity, double t) {
  Box3D m = b;
  m.center += velocity * t;
  return m;
}

}  // namespace

std::string toString(HitKind k) {
  switch (k) {
    case HitKind::Vehicle:
      return "vehicle";
    case HitKind::Vru:
      return "vru";
    case HitKind::Static:
      return "static";
  }
  return "?";
}

Box3D egoBox(const BicycleState& ego) {
  const VehicleParams& v = egoVehicle();
  Box3D b;
  const Eigen::Vector2d dir(std::cos(ego.yaw), std::sin(ego.yaw));
  const Eigen::Vector2d c = Eigen::Vector2d(ego.x, ego.y) + v.center_ahead_of_rear_axle * dir;
  b.center = Eigen::Vector3d(c.x(), c.y(), 0.5 * v.height);
  b.size = Eigen::Vector3d(v.length, v.width, v.height);
  b.rotation = quaternionFromYaw(ego.yaw);
  return b;
}

bool overlaps(const Box3D& a, const Box3D& b) {
  const double a0 = a.center.z() - 0.5 * a.height(), a1 = a.center.z() + 0.5 * a.height();
  const double b0 = b.center.z() - 0.5 * b.height(), b1 = b.center.z() + 0.5 * b.height();
  if (a1 < b0 || b1 < a0) return false;
  if ((a.center.head<2>() - b.center.head<2>()).norm() > 0.5 * (a.size.head<2>().norm() + b.size.head<2>().norm())) {
    return false;
  }
  return quadsOverlap(a.bevCorners(), b.bevCorners());
}

std::vector<Collision> detectCollisions(const StepState& step, const std::vector<ActorShape>& actors, const World& world,
                                        std::map<std::string, bool>& hit) {
  std::vector<Collision> out;
  const Box3D ego = egoBox(step.ego);
  const auto record = [&](const std::string& id, const std::string& category, const std::vector<WorldPart>& parts,
                          const std::optional<Box3D>& annotation, double speed) {
    if (hit.count(id)) return;
    for (const auto& p : parts) {
      if (p.label >= 11 && p.label <= 14) continue;  // ground classes: driven on, not hit
      if (!overlaps(ego, p.box)) continue;
      Collision c;
      c.t = step.t;
      c.object = id;
      c.kind = kindOf(category);
      c.at_fault = atFault(step, p.box.center, speed);
      c.inside_box = annotation && overlaps(ego, *annotation);
      c.ego_speed = step.ego.speed;
      hit[id] = c.at_fault;
      out.push_back(c);
      return;
    }
  };
  for (const auto& a : actors) record(a.id, a.category, a.parts, a.body, a.velocity.norm());
  for (const auto& o : world.objects) record("static/" + o.id, o.category, o.parts, o.annotation, 0.0);
  return out;
}

double timeToCollision(const BicycleState& ego, const std::vector<ActorShape>& actors, double horizon_s, double dt) {
  const Box3D now = egoBox(ego);
  const Eigen::Vector3d v(ego.speed * std::cos(ego.yaw), ego.speed * std::sin(ego.yaw), 0.0);
  for (double t = dt; t <= horizon_s + 1e-9; t += dt) {
    const Box3D e = moved(now, v, t);
    for (const auto& a : actors) {
      if ((a.full_extent.center - now.center).head<2>().norm() > 40.0 + ego.speed * horizon_s) continue;
      if (overlaps(e, moved(a.full_extent, a.velocity, t))) return t;
    }
  }
  return std::numeric_limits<double>::infinity();
}

namespace {
double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double u = d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + u * d)).norm();
}

double rectangleDistance(const Box3D& a, const Box3D& b) {
  const auto ca = a.bevCorners(), cb = b.bevCorners();
  if (quadsOverlap(ca, cb)) return 0.0;
  double best = INFINITY;
  for (int i = 0; i < 4; ++i) {
    for (int k = 0; k < 4; ++k) {
      best = std::min(best, pointSegmentDistance(ca.col(i), cb.col(k), cb.col((k + 1) % 4)));
      best = std::min(best, pointSegmentDistance(cb.col(i), ca.col(k), ca.col((k + 1) % 4)));
    }
  }
  return best;
}
}  // namespace

double nearestActorDistance(const BicycleState& ego, const std::vector<ActorShape>& actors) {
  const Box3D e = egoBox(ego);
  double best = INFINITY;
  for (const auto& a : actors) {
    if ((a.full_extent.center - e.center).head<2>().norm() - 0.5 * a.full_extent.size.head<2>().norm() > best) continue;
    best = std::min(best, rectangleDistance(e, a.full_extent));
  }
  return best;
}

bool onDrivable(const BicycleState& ego, double tolerance_m, const std::function<bool(const Eigen::Vector2d&)>& drivable_at) {
  Box3D b = egoBox(ego);
  b.size.x() = std::max(0.0, b.size.x() - 2 * tolerance_m);
  b.size.y() = std::max(0.0, b.size.y() - 2 * tolerance_m);
  const auto corners = b.bevCorners();
  for (int k = 0; k < 4; ++k) {
    if (!drivable_at(corners.col(k))) return false;
  }
  return true;
}

bool onDrivable(const BicycleState& ego, const World& world, double tolerance_m) {
  return onDrivable(ego, tolerance_m, [&](const Eigen::Vector2d& p) { return world.ground.isDrivable(p.x(), p.y()); });
}

namespace {

// Comfort from the realised states, each step's raw values and their differences over one step
// (the `raw` convention): longitudinal acceleration and jerk, lateral acceleration (v x yaw rate),
// yaw rate and yaw acceleration.
bool comfortRaw(const std::vector<StepState>& steps, const ScoringConfig& sc, double wheelbase, EpisodeMetrics& m) {
  bool ok = true;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const BicycleState& e = steps[k].ego;
    const double yaw_rate = e.yawRate(wheelbase);
    m.max_lon_accel = std::max(m.max_lon_accel, e.acceleration);
    m.min_lon_accel = std::min(m.min_lon_accel, e.acceleration);
    m.max_abs_lat_accel = std::max(m.max_abs_lat_accel, std::abs(e.speed * yaw_rate));
    m.max_abs_yaw_rate = std::max(m.max_abs_yaw_rate, std::abs(yaw_rate));
    ok = ok && e.acceleration >= sc.min_lon_accel && e.acceleration <= sc.max_lon_accel &&
         std::abs(e.speed * yaw_rate) <= sc.max_abs_lat_accel && std::abs(yaw_rate) <= sc.max_abs_yaw_rate;
    if (k == 0) continue;
    const double dt = steps[k].t - steps[k - 1].t;
    if (dt <= 0) continue;
    const double jerk = (e.acceleration - steps[k - 1].ego.acceleration) / dt;
    const double yaw_accel = (yaw_rate - steps[k - 1].ego.yawRate(wheelbase)) / dt;
    m.max_abs_jerk = std::max(m.max_abs_jerk, std::abs(jerk));
    ok = ok && std::abs(jerk) <= sc.max_abs_lon_jerk && std::abs(yaw_accel) <= sc.max_abs_yaw_accel;
  }
  return ok;
}

// Rounded to 8 decimals, as nuPlan's extractors do.
std::vector<double> rounded8(std::vector<double> v) {
  for (double& x : v) x = std::round(x * 1e8) / 1e8;
  return v;
}

// Whether every value lies strictly inside (lo, hi), nuPlan's within_bound.
bool within(const std::vector<double>& v, double lo, double hi) {
  return std::all_of(v.begin(), v.end(), [&](double x) { return x > lo && x < hi; });
}

// nuPlan's comfort (nuplan-devkit's state extractors and ego_*_metric, the `nuplan` convention):
// accelerations smoothed by a Savitzky-Golay filter (window 8, degree 2), jerks its derivative
// (window 15, degree 2), yaw rate and yaw acceleration derivatives of the unwrapped heading
// (window 5; degree 2 and 3), each window cut to the episode's length, values rounded to 8
// decimals, all strictly within the bounds; the lateral acceleration is v x yaw rate, the jerk
// bound (8.37) applies to the magnitude of the acceleration. An episode too short for a fit (fewer
// steps than a degree + 1) passes the checks it cannot make.
bool comfortNuplan(const std::vector<StepState>& steps, const ScoringConfig& sc, double wheelbase, EpisodeMetrics& m) {
  if (steps.size() < 2) return true;
  const ComfortSeries c = nuplanComfortSeries(steps, wheelbase);
  const auto extreme = [](const std::vector<double>& v, bool absolute, bool lowest) {
    double e = 0.0;
    for (double x : v) e = lowest ? std::min(e, x) : std::max(e, absolute ? std::abs(x) : x);
    return e;
  };
  m.max_lon_accel = extreme(c.lon, false, false);
  m.min_lon_accel = extreme(c.lon, false, true);
  m.max_abs_lat_accel = extreme(c.lat, true, false);
  m.max_abs_yaw_rate = extreme(c.yaw_rate, true, false);
  m.max_abs_jerk = extreme(c.lon_jerk, true, false);
  return within(c.lon, sc.min_lon_accel, sc.max_lon_accel) && within(c.lat, -sc.max_abs_lat_accel, sc.max_abs_lat_accel) &&
         within(c.jerk, -sc.max_abs_jerk, sc.max_abs_jerk) && within(c.lon_jerk, -sc.max_abs_lon_jerk, sc.max_abs_lon_jerk) &&
         within(c.yaw_accel, -sc.max_abs_yaw_accel, sc.max_abs_yaw_accel) &&
         within(c.yaw_rate, -sc.max_abs_yaw_rate, sc.max_abs_yaw_rate);
}

// 1 at or under the limit; falls linearly to 0 at `tolerance` over it, averaged over time.
double speedLimitScore(const std::vector<StepState>& steps, double tolerance) {
  if (steps.empty()) return 1.0;
  double over = 0;
  for (const auto& s : steps) over += std::clamp((s.ego.speed - s.speed_limit) / tolerance, 0.0, 1.0);
  return 1.0 - over / steps.size();
}

void score(const ScoringConfig& sc, EpisodeMetrics& m) {
  const bool hard = m.at_fault_by_kind["vehicle"] + m.at_fault_by_kind["vru"] > 0;
  m.multipliers["no_at_fault_collision"] = hard ? 0.0 : m.at_fault_by_kind["static"] > 0 ? sc.static_collision_multiplier : 1.0;
  m.multipliers["drivable_area_compliance"] = m.drivable_compliant ? 1.0 : 0.0;
  m.multipliers["ego_making_progress"] = m.progress_ratio >= sc.min_progress_ratio ? 1.0 : 0.0;
  m.multipliers["red_light"] = std::pow(sc.red_light_multiplier, m.red_light_violations);
  m.multipliers["driving_direction_compliance"] =
      m.max_wrong_way_m <= sc.wrong_way_ok_m ? 1.0 : m.max_wrong_way_m <= sc.wrong_way_max_m ? 0.5 : 0.0;
  m.subscores["progress"] = std::clamp(m.progress_ratio, 0.0, 1.0);
  m.subscores["time_to_collision"] = m.min_ttc_s >= sc.min_ttc_s ? 1.0 : 0.0;
  m.subscores["speed_limit_compliance"] = m.speed_limit_score;
  m.subscores["comfort"] = m.comfortable ? 1.0 : 0.0;
  const double weighted = (sc.weight_progress * m.subscores["progress"] + sc.weight_ttc * m.subscores["time_to_collision"] +
                           sc.weight_speed_limit * m.subscores["speed_limit_compliance"] +
                           sc.weight_comfort * m.subscores["comfort"]) /
                          (sc.weight_progress + sc.weight_ttc + sc.weight_speed_limit + sc.weight_comfort);
  double product = 1.0;
  for (const auto& [name, value] : m.multipliers) product *= value;
  m.score = product * weighted;
}

}  // namespace

double wrongWayDistance(const SumoNet& net, const Eigen::Vector2d& p, const Eigen::Vector2d& d,
                        const std::set<std::string>* route_lanes) {
  const double length = d.norm();
  if (length < 1e-6) return 0.0;
  bool on_lane = false, along = false, on_route = false, along_route = false;
  for (const auto& e : net.edges) {
    for (const auto& l : e.lanes) {
      if (l.pedestrian_only) continue;
      const bool route = route_lanes && route_lanes->count(l.id);
      if (route_lanes && !route && !e.isNormal()) continue;  // another movement's junction lane
      for (std::size_t i = 1; i < l.shape.size(); ++i) {
        const Eigen::Vector2d a = l.shape[i - 1], seg = l.shape[i] - a;
        const double len2 = seg.squaredNorm();
        if (len2 < 1e-9) continue;
        const double u = std::clamp((p - a).dot(seg) / len2, 0.0, 1.0);
        if ((a + u * seg - p).norm() > 0.5 * l.width) continue;
        (route ? on_route : on_lane) = true;
        if (seg.dot(d) >= 0.0) (route ? along_route : along) = true;
      }
    }
  }
  if (on_route) return along_route ? 0.0 : length;
  return on_lane && !along ? length : 0.0;
}

double maxWrongWayInWindow(const std::vector<double>& wrong_way_m, int window_steps) {
  double best = 0.0, sum = 0.0;
  for (std::size_t k = 0; k < wrong_way_m.size(); ++k) {
    sum += wrong_way_m[k];
    if (k >= static_cast<std::size_t>(std::max(1, window_steps))) sum -= wrong_way_m[k - std::max(1, window_steps)];
    best = std::max(best, sum);
  }
  return best;
}

ComfortSeries nuplanComfortSeries(const std::vector<StepState>& steps, double wheelbase, int yaw_accel_degree) {
  ComfortSeries c;
  const int n = static_cast<int>(steps.size());
  if (n < 2) return c;
  const double dt = (steps.back().t - steps.front().t) / (n - 1);
  std::vector<double> ax, ay, mag, heading;
  for (const auto& s : steps) {
    ax.push_back(s.ego.acceleration);
    ay.push_back(s.ego.speed * s.ego.yawRate(wheelbase));
    mag.push_back(std::hypot(ax.back(), ay.back()));
    heading.push_back(heading.empty() ? s.ego.yaw : heading.back() + std::remainder(s.ego.yaw - heading.back(), 2 * M_PI));
  }
  const auto filter = [&](const std::vector<double>& y, int window, int degree, int deriv) {
    window = std::min(window, n);
    return window > degree ? rounded8(savitzkyGolay(y, window, degree, deriv, dt)) : std::vector<double>{};
  };
  c.lon = filter(ax, 8, 2, 0);
  c.lat = filter(ay, 8, 2, 0);
  c.magnitude = filter(mag, 8, 2, 0);
  if (!c.lon.empty()) c.lon_jerk = filter(c.lon, 15, 2, 1);
  if (!c.magnitude.empty()) c.jerk = filter(c.magnitude, 15, 2, 1);
  c.yaw_rate = filter(heading, 5, 2, 1);
  c.yaw_accel = filter(heading, 5, yaw_accel_degree, 2);
  return c;
}

bool nuplanComfortable(const std::vector<StepState>& steps, const ScoringConfig& scoring, double wheelbase) {
  EpisodeMetrics scratch;
  return comfortNuplan(steps, scoring, wheelbase, scratch);
}

EpisodeMetrics episodeMetrics(const EpisodeTrace& trace, double expert_progress_m, double route_length_m,
                              const ScoringConfig& sc, double wheelbase) {
  const auto& steps = trace.steps;
  const auto& ttc = trace.ttc;
  EpisodeMetrics m;
  for (const char* k : {"vehicle", "vru", "static"}) m.at_fault_by_kind[k] = 0;
  for (const auto& c : trace.collisions) {
    if (!c.at_fault) {
      ++m.collisions_not_at_fault;
      continue;
    }
    ++m.collisions_at_fault;
    ++m.at_fault_by_kind[toString(c.kind)];
    m.at_fault_outside_box += c.inside_box ? 0 : 1;
  }
  m.drivable_compliant = std::all_of(trace.on_drivable.begin(), trace.on_drivable.end(), [](bool b) { return b; });
  m.progress_m = steps.empty() ? 0.0 : steps.back().progress_m;
  m.expert_progress_m = expert_progress_m;
  // nuPlan: the ratio to the expert; an expert that barely moved makes any progress complete.
  m.progress_ratio = expert_progress_m > 1.0 ? m.progress_m / expert_progress_m : 1.0;
  m.route_completion = route_length_m > 0 ? std::clamp(m.progress_m / route_length_m, 0.0, 1.0) : 0.0;
  for (std::size_t k = 0; k < ttc.size() && k < steps.size(); ++k) {
    if (steps[k].ego.speed > 0.05) m.min_ttc_s = std::min(m.min_ttc_s, ttc[k]);  // a stopped ego threatens nobody
  }
  m.speed_limit_score = speedLimitScore(steps, sc.speed_limit_tolerance);
  m.comfortable = sc.comfort_convention == "raw" ? comfortRaw(steps, sc, wheelbase, m) : comfortNuplan(steps, sc, wheelbase, m);
  m.red_light_violations = trace.red_light_violations;
  const double dt = steps.size() > 1 ? steps[1].t - steps[0].t : 0.1;
  m.max_wrong_way_m = maxWrongWayInWindow(trace.wrong_way_m, static_cast<int>(std::lround(sc.wrong_way_window_s / dt)));
  const auto near = std::count_if(trace.nearest_actor_m.begin(), trace.nearest_actor_m.end(),
                                  [&](double d) { return d <= sc.actor_near_m; });
  m.actor_share = trace.nearest_actor_m.empty() ? 0.0 : double(near) / double(trace.nearest_actor_m.size());
  score(sc, m);
  return m;
}

}  // namespace occloop
