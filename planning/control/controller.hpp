#pragma once
// Controllers (a registry) move the ego along a planned trajectory for one simulation step, the
// tracker and the propagation together as nuPlan's EgoController does:
//   lqr_pid           LQR on the lateral error model (lateral error, heading error, steering) with
//                     steering-rate input, PID on speed, both feeding the kinematic bicycle (default)
//   pure_pursuit      a look-ahead point on the reference steers, PID on speed, bicycle model
//   perfect_tracking  the ego is put on the reference at t + dt (ablations: no tracking error)
// A reference is a timed trajectory in a fixed frame whose first point is the ego at the time the
// plan was made (TrajectoryPoint::t absolute, increasing).

#include <functional>
#include <memory>
#include <string>

#include "core/config/domain.hpp"
#include "core/registry/registry.hpp"
#include "planning/control/kinematic_bicycle.hpp"
#include "planning/core/trajectory.hpp"

namespace occloop {

// The reference at time t: linear in x, y and speed, heading along the shortest turn; clamped to
// the first and last points. Throws std::invalid_argument for an empty reference.
TrajectoryPoint interpolateReference(const Trajectory& reference, double t);
// The reference's curvature near time t (heading change over arc length between neighbours).
double referenceCurvature(const Trajectory& reference, double t);

struct ControllerParams {
  // lqr_pid: the weights of nuPlan's lateral LQR (lateral error 1, heading error 10, steering 0;
  // steering rate 1) over a horizon of `lqr_horizon` steps of `lqr_dt`.
  double q_lateral = 1.0, q_heading = 10.0, q_steering = 0.0, r_steering_rate = 1.0;
  double lqr_dt = 0.1;
  int lqr_horizon = 10;
  // Longitudinal PID on the speed error at `speed_lookahead_s` ahead, plus the reference's acceleration.
  double kp_speed = 1.0, ki_speed = 0.05, kd_speed = 0.0;
  double speed_lookahead_s = 0.2;
  // The stop: where the ego and the reference's speed `stopping_lookahead_s` ahead are both under
  // `stopping_speed`, the ego brakes to rest at -stopping_gain * speed. Below `stopping_speed` the
  // LQR also holds the steering (no wind-up at rest). nuPlan's LQR tracker decides its stop one
  // tracking horizon ahead (10 steps of 0.1 s: stopping_lookahead_s 1), which frees a plan that
  // pulls away too gently to pass the stopping speed within 0.2 s; but in a queue the ego then
  // creeps at a few tenths of a m/s after plans whose curvature is near the sampler's limit and
  // swerves off the road with that steering as it pulls away (README, "The closed loop on logs"),
  // so 0.2 stays the default.
  double stopping_speed = 0.2;
  double stopping_gain = 0.5;
  double stopping_lookahead_s = 0.2;
  // pure_pursuit: look-ahead distance max(min, gain * speed).
  double lookahead_min_m = 3.0, lookahead_gain_s = 0.8;
  BicycleModelParams model;
  template <class A>
  void visit(A& a) {
    a("q_lateral", q_lateral, Domain::nonNegative());
    a("q_heading", q_heading, Domain::nonNegative());
    a("q_steering", q_steering, Domain::nonNegative());
    a("r_steering_rate", r_steering_rate, Domain::positive());
    a("lqr_dt", lqr_dt, Domain::openClosed(0, 1));
    a("lqr_horizon", lqr_horizon, Domain::closed(1, 1000));
    a("kp_speed", kp_speed, Domain::nonNegative());
    a("ki_speed", ki_speed, Domain::nonNegative());
    a("kd_speed", kd_speed, Domain::nonNegative());
    a("speed_lookahead_s", speed_lookahead_s, Domain::nonNegative());
    a("stopping_speed", stopping_speed, Domain::nonNegative());
    a("stopping_gain", stopping_gain, Domain::nonNegative());
    a("stopping_lookahead_s", stopping_lookahead_s, Domain::nonNegative());
    a("lookahead_min_m", lookahead_min_m, Domain::positive());
    a("lookahead_gain_s", lookahead_gain_s, Domain::nonNegative());
    a("model", model);
  }
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  // Forgets integrator state (a new episode).
  virtual void reset() {}
  // The ego's state at time t + dt, tracking `reference` from `state` at time t.
  virtual BicycleState step(const BicycleState& state, const Trajectory& reference, double t, double dt) = 0;
};

using ControllerFactory = std::function<std::unique_ptr<Controller>(const ControllerParams&, const VehicleParams&)>;
Registry<ControllerFactory>& controllerRegistry();
void registerBuiltinControllers();
std::vector<std::string> controllerNames();  // built-ins included
std::unique_ptr<Controller> makeController(const std::string& name, const ControllerParams& params = {},
                                           const VehicleParams& vehicle = egoVehicle());

}  // namespace occloop
