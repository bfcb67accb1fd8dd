#include "planning/control/controller.hpp"

#include "core/geometry/polyline.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

namespace occloop {
namespace {

double wrap(double a) { return std::remainder(a, 2.0 * M_PI); }

std::vector<Eigen::Vector2d> pathOf(const Trajectory& ref) {
  std::vector<Eigen::Vector2d> line;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    if (line.empty() || (line.back() - ref.xy(k)).norm() > 1e-9) line.push_back(ref.xy(k));
  }
  if (line.size() == 1) {  // a reference at rest: a short stub along its heading
    line.push_back(line[0] + 1e-3 * Eigen::Vector2d(std::cos(ref.points[0].yaw), std::sin(ref.points[0].yaw)));
  }
  return line;
}

// Longitudinal PID on the speed error, with the reference's own acceleration as feed-forward.
class SpeedPid {
 public:
  explicit SpeedPid(const ControllerParams& p) : p_(p) {}
  void reset() {
    integral_ = 0.0;
    previous_error_.reset();
  }
  double acceleration(const BicycleState& s, const Trajectory& ref, double t, double dt) {
    const double v_stop = interpolateReference(ref, t + p_.stopping_lookahead_s).v;
    if (v_stop < p_.stopping_speed && s.speed < p_.stopping_speed) {
      reset();
      return -p_.stopping_gain * s.speed;
    }
    const double ahead = t + p_.speed_lookahead_s;
    const double v_ref = interpolateReference(ref, ahead).v;
    const double a_ref = (interpolateReference(ref, ahead + 0.5 * dt).v - interpolateReference(ref, ahead - 0.5 * dt).v) / dt;
    const double error = v_ref - s.speed;
    integral_ = std::clamp(integral_ + error * dt, -5.0, 5.0);
    const double derivative = previous_error_ ? (error - *previous_error_) / dt : 0.0;
    previous_error_ = error;
    return a_ref + p_.kp_speed * error + p_.ki_speed * integral_ + p_.kd_speed * derivative;
  }

 private:
  ControllerParams p_;
  double integral_ = 0.0;
  std::optional<double> previous_error_;
};

// LQR on (lateral error, heading error, steering offset from the curvature's feed-forward) with
// steering rate as input, over a finite horizon (the first gain of the backward Riccati pass).
class LqrPidController : public Controller {
 public:
  LqrPidController(const ControllerParams& p, const VehicleParams& v) : p_(p), model_(v, p.model), pid_(p) {}
  std::string name() const override { return "lqr_pid"; }
  void reset() override { pid_.reset(); }
  BicycleState step(const BicycleState& s, const Trajectory& ref, double t, double dt) override {
    BicycleCommand u;
    u.acceleration = pid_.acceleration(s, ref, t, dt);
    u.steering = steering(s, ref, dt);
    return model_.step(s, u, dt);
  }

 private:
  double steering(const BicycleState& s, const Trajectory& ref, double dt) const {
    // At rest the errors cannot shrink, and integrating the steering rate would wind the wheels to
    // the lock (the ego would then set off turning sharply): hold them until it moves.
    if (s.speed < p_.stopping_speed) return s.steering;
    const std::vector<Eigen::Vector2d> path = pathOf(ref);
    const PolylinePoint q = projectOntoPolyline(path, {s.x, s.y});
    const double e_lat = q.lateral;
    const double e_head = wrap(s.yaw - q.heading);
    const double wheelbase = model_.vehicle().wheelbase;
    const double t_near = nearestTime(ref, path, q.s);
    const double feed_forward = std::atan(wheelbase * referenceCurvature(ref, t_near));
    const double v = std::max(s.speed, 0.5);  // the error model degenerates at rest
    const double h = p_.lqr_dt;
    Eigen::Matrix3d A;
    A << 1, v * h, 0, 0, 1, v * h / (wheelbase * std::pow(std::cos(feed_forward), 2)), 0, 0, 1;
    const Eigen::Vector3d B(0, 0, h);
    const Eigen::Matrix3d Q = Eigen::Vector3d(p_.q_lateral, p_.q_heading, p_.q_steering).asDiagonal();
    Eigen::Matrix3d P = Q;
    Eigen::RowVector3d K = Eigen::RowVector3d::Zero();
    for (int k = 0; k < std::max(1, p_.lqr_horizon); ++k) {
      const double denom = p_.r_steering_rate + (B.transpose() * P * B)(0, 0);
      K = (B.transpose() * P * A) / denom;
      P = Q + A.transpose() * P * (A - B * K);
    }
    const Eigen::Vector3d e(e_lat, e_head, s.steering - feed_forward);
    const double rate = -(K * e)(0, 0);
    return s.steering + rate * dt;
  }

  // The reference's time where its path reaches arc length s (the path drops repeated points, so
  // its vertices are matched back to the reference's by position).
  static double nearestTime(const Trajectory& ref, const std::vector<Eigen::Vector2d>& path, double s_target) {
    const PolylinePoint at = pointAtArcLength(path, s_target);
    std::size_t best = 0;
    double best_d = INFINITY;
    for (std::size_t k = 0; k < ref.size(); ++k) {
      const double d = (ref.xy(k) - at.xy).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = k;
      }
    }
    return ref.points[best].t;
  }

  ControllerParams p_;
  KinematicBicycle model_;
  SpeedPid pid_;
};

class PurePursuitController : public Controller {
 public:
  PurePursuitController(const ControllerParams& p, const VehicleParams& v) : p_(p), model_(v, p.model), pid_(p) {}
  std::string name() const override { return "pure_pursuit"; }
  void reset() override { pid_.reset(); }
  BicycleState step(const BicycleState& s, const Trajectory& ref, double t, double dt) override {
    const double lookahead = std::max(p_.lookahead_min_m, p_.lookahead_gain_s * s.speed);
    const std::vector<Eigen::Vector2d> path = pathOf(ref);
    const PolylinePoint here = projectOntoPolyline(path, {s.x, s.y});
    const PolylinePoint target = pointAtArcLength(path, here.s + lookahead);
    const Eigen::Vector2d d = target.xy - Eigen::Vector2d(s.x, s.y);
    const double alpha = wrap(std::atan2(d.y(), d.x()) - s.yaw);
    BicycleCommand u;
    u.steering = std::atan(2.0 * model_.vehicle().wheelbase * std::sin(alpha) / std::max(1e-3, d.norm()));
    u.acceleration = pid_.acceleration(s, ref, t, dt);
    return model_.step(s, u, dt);
  }

 private:
  ControllerParams p_;
  KinematicBicycle model_;
  SpeedPid pid_;
};

class PerfectTracking : public Controller {
 public:
  explicit PerfectTracking(const VehicleParams& v) : wheelbase_(v.wheelbase) {}
  std::string name() const override { return "perfect_tracking"; }
  BicycleState step(const BicycleState& s, const Trajectory& ref, double t, double dt) override {
    const TrajectoryPoint p = interpolateReference(ref, t + dt);
    BicycleState n;
    n.x = p.x;
    n.y = p.y;
    n.yaw = p.yaw;
    n.speed = std::max(0.0, p.v);
    n.acceleration = (n.speed - s.speed) / dt;
    n.steering = std::atan(wheelbase_ * referenceCurvature(ref, t + dt));
    return n;
  }

 private:
  double wheelbase_;
};

}  // namespace

TrajectoryPoint interpolateReference(const Trajectory& ref, double t) {
  if (ref.points.empty()) throw std::invalid_argument("controller: empty reference");
  if (t <= ref.points.front().t) return ref.points.front();
  if (t >= ref.points.back().t) return ref.points.back();
  std::size_t k = 1;
  while (ref.points[k].t < t) ++k;
  const TrajectoryPoint& a = ref.points[k - 1];
  const TrajectoryPoint& b = ref.points[k];
  const double u = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
  TrajectoryPoint p;
  p.t = t;
  p.x = a.x + u * (b.x - a.x);
  p.y = a.y + u * (b.y - a.y);
  p.yaw = wrap(a.yaw + u * wrap(b.yaw - a.yaw));
  p.v = a.v + u * (b.v - a.v);
  return p;
}

double referenceCurvature(const Trajectory& ref, double t) {
  if (ref.size() < 3) return 0.0;
  std::size_t k = 1;
  while (k + 1 < ref.size() - 1 && ref.points[k].t < t) ++k;
  const double heading_change = wrap(ref.points[k + 1].yaw - ref.points[k - 1].yaw);
  const double arc = (ref.xy(k) - ref.xy(k - 1)).norm() + (ref.xy(k + 1) - ref.xy(k)).norm();
  return arc > 1e-6 ? heading_change / arc : 0.0;
}

Registry<ControllerFactory>& controllerRegistry() {
  static Registry<ControllerFactory> registry("controller");
  return registry;
}

void registerBuiltinControllers() {
  auto& r = controllerRegistry();
  r.add("lqr_pid", [](const ControllerParams& p, const VehicleParams& v) { return std::make_unique<LqrPidController>(p, v); });
  r.add("pure_pursuit",
        [](const ControllerParams& p, const VehicleParams& v) { return std::make_unique<PurePursuitController>(p, v); });
  r.add("perfect_tracking", [](const ControllerParams&, const VehicleParams& v) { return std::make_unique<PerfectTracking>(v); });
}

std::vector<std::string> controllerNames() {
  registerBuiltinControllers();
  return controllerRegistry().names();
}

std::unique_ptr<Controller> makeController(const std::string& name, const ControllerParams& params,
                                           const VehicleParams& vehicle) {
  registerBuiltinControllers();
  return controllerRegistry().get(name)(params, vehicle);
}

}  // namespace occloop
