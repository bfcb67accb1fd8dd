#pragma once
// The kinematic bicycle model about the rear axle (nuPlan's propagation model): the commanded
// acceleration and steering angle reach the vehicle through first-order lags, within the
// vehicle's steering angle and rate limits and the model's acceleration and jerk limits; the ego
// never reverses. Closed-loop propagation and planners that roll out candidates both use it.
//
//   x' = v cos(yaw), y' = v sin(yaw), yaw' = v tan(steering) / wheelbase, v' = a

#include <string>

#include "core/config/domain.hpp"
#include "core/vehicle/vehicle_params.hpp"

namespace occloop {

struct BicycleState {
  double x = 0.0, y = 0.0, yaw = 0.0;  // rear-axle midpoint, heading (rad, counter-clockwise from +x)
  double speed = 0.0;                  // m/s, >= 0
  double acceleration = 0.0;           // m/s^2, as realised after the lag
  double steering = 0.0;               // rad, front-wheel angle, as realised after the lag
  double yawRate(double wheelbase) const;
};

struct BicycleCommand {
  double acceleration = 0.0;  // m/s^2, wanted
  double steering = 0.0;      // rad, wanted
};

struct BicycleModelParams {
  double acceleration_time_constant = 0.2;  // s (nuPlan)
  double steering_time_constant = 0.05;     // s (nuPlan)
  double max_acceleration = 3.0;            // m/s^2
  double max_deceleration = 6.0;            // m/s^2 (a positive number)
  double max_jerk = 8.37;                   // m/s^3 (nuPlan's comfort bound on |jerk|)
  template <class A>
  void visit(A& a) {
    a("acceleration_time_constant", acceleration_time_constant, Domain::nonNegative());
    a("steering_time_constant", steering_time_constant, Domain::nonNegative());
    a("max_acceleration", max_acceleration, Domain::positive());
    a("max_deceleration", max_deceleration, Domain::positive());
    a("max_jerk", max_jerk, Domain::positive());
  }
};

class KinematicBicycle {
 public:
  // Throws std::invalid_argument for non-positive time constants or limits.
  explicit KinematicBicycle(const VehicleParams& vehicle = egoVehicle(), BicycleModelParams params = {});
  // The state after `dt` seconds under `command` (integrated in steps of at most 0.05 s).
  BicycleState step(const BicycleState& state, const BicycleCommand& command, double dt) const;
  const VehicleParams& vehicle() const { return vehicle_; }
  const BicycleModelParams& params() const { return params_; }

 private:
  BicycleState substep(const BicycleState& s, const BicycleCommand& u, double dt) const;

  VehicleParams vehicle_;
  BicycleModelParams params_;
};

}  // namespace occloop
