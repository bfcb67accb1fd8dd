#include "planning/control/kinematic_bicycle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace occloop {

double BicycleState::yawRate(double wheelbase) const { return speed * std::tan(steering) / wheelbase; }

KinematicBicycle::KinematicBicycle(const VehicleParams& vehicle, BicycleModelParams params)
    : vehicle_(vehicle), params_(params) {
  vehicle_.validate("kinematic bicycle");
  const double values[] = {params_.acceleration_time_constant, params_.steering_time_constant, params_.max_acceleration,
                           params_.max_deceleration, params_.max_jerk};
  for (double v : values) {
    if (!(std::isfinite(v) && v > 0)) throw std::invalid_argument("kinematic bicycle: time constants and limits must be positive");
  }
}

BicycleState KinematicBicycle::substep(const BicycleState& s, const BicycleCommand& u, double dt) const {
  BicycleState n = s;
  // First-order lags in their implicit discrete form (stable for any dt), then the rate limits.
  const double wanted_accel = std::clamp(u.acceleration, -params_.max_deceleration, params_.max_acceleration);
  double accel = s.acceleration + dt / (dt + params_.acceleration_time_constant) * (wanted_accel - s.acceleration);
  const double max_da = params_.max_jerk * dt;
  accel = std::clamp(accel, s.acceleration - max_da, s.acceleration + max_da);
  const double lock = vehicle_.max_steering_angle;
  const double wanted_steer = std::clamp(u.steering, -lock, lock);
  double steer = s.steering + dt / (dt + params_.steering_time_constant) * (wanted_steer - s.steering);
  const double max_ds = vehicle_.max_steering_rate * dt;
  steer = std::clamp(steer, s.steering - max_ds, s.steering + max_ds);
  // Kinematics at the midpoint of the interval (second order in dt); the ego never reverses.
  const double v_end = std::max(0.0, s.speed + accel * dt);
  const double v_mid = 0.5 * (s.speed + v_end);
  const double yaw_rate = v_mid * std::tan(steer) / vehicle_.wheelbase;
  const double yaw_mid = s.yaw + 0.5 * yaw_rate * dt;
  n.x = s.x + v_mid * std::cos(yaw_mid) * dt;
  n.y = s.y + v_mid * std::sin(yaw_mid) * dt;
  n.yaw = std::remainder(s.yaw + yaw_rate * dt, 2.0 * M_PI);
  n.speed = v_end;
  n.acceleration = v_end > 0.0 || accel > 0.0 ? accel : 0.0;  // standing still: no deceleration left
  n.steering = steer;
  return n;
}

BicycleState KinematicBicycle::step(const BicycleState& state, const BicycleCommand& command, double dt) const {
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("kinematic bicycle: dt must be positive");
  const int n = std::max(1, static_cast<int>(std::ceil(dt / 0.05 - 1e-9)));
  BicycleState s = state;
  for (int i = 0; i < n; ++i) s = substep(s, command, dt / n);
  return s;
}

}  // namespace occloop
