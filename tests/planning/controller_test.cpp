// The kinematic bicycle and the controllers: limits, and tracking accuracy on a straight line at
// 10 m/s and a 30 m-radius curve.

#include "planning/control/controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

// A reference sampled every 0.1 s for `seconds`: a straight line along +x, or a counter-clockwise
// circle of `radius` starting at the origin heading +x.
Trajectory reference(double speed, double seconds, double radius = 0.0) {
  Trajectory ref;
  for (int k = 0; k * 0.1 <= seconds + 1e-9; ++k) {
    const double t = 0.1 * k, s = speed * t;
    TrajectoryPoint p;
    p.t = t;
    p.v = speed;
    if (radius > 0) {
      const double theta = s / radius;
      p.x = radius * std::sin(theta);
      p.y = radius * (1 - std::cos(theta));
      p.yaw = std::remainder(theta, 2 * M_PI);
    } else {
      p.x = s;
    }
    ref.points.push_back(p);
  }
  return ref;
}

// RMS of the distance to the path over a run of `seconds` at 10 Hz.
double trackingRms(const std::string& controller, const Trajectory& ref, BicycleState start, double seconds,
                   double radius) {
  auto c = makeController(controller);
  BicycleState s = start;
  double sum = 0;
  int n = 0;
  for (double t = 0; t < seconds - 1e-9; t += 0.1) {
    s = c->step(s, ref, t, 0.1);
    const double e = radius > 0 ? std::hypot(s.x, s.y - radius) - radius : s.y;
    sum += e * e;
    ++n;
  }
  return std::sqrt(sum / n);
}

TEST(KinematicBicycle, StraightAtConstantSpeedAndLimits) {
  const KinematicBicycle model;
  BicycleState s;
  s.speed = 10;
  for (int k = 0; k < 10; ++k) s = model.step(s, {0.0, 0.0}, 0.1);
  EXPECT_NEAR(s.x, 10.0, 1e-9);
  EXPECT_NEAR(s.y, 0.0, 1e-12);
  // A full-lock command is limited by the steering rate, then by the lock.
  BicycleState turn;
  turn.speed = 5;
  turn = model.step(turn, {0.0, 1.5}, 0.1);
  EXPECT_LE(turn.steering, egoVehicle().max_steering_rate * 0.1 + 1e-12);
  for (int k = 0; k < 50; ++k) turn = model.step(turn, {0.0, 1.5}, 0.1);
  EXPECT_NEAR(turn.steering, egoVehicle().max_steering_angle, 1e-9);
  EXPECT_NEAR(turn.yawRate(egoVehicle().wheelbase), 5 * std::tan(turn.steering) / 2.588, 1e-9);
  // Braking stops the ego; it never reverses.
  BicycleState brake;
  brake.speed = 2;
  for (int k = 0; k < 30; ++k) brake = model.step(brake, {-6.0, 0.0}, 0.1);
  EXPECT_EQ(brake.speed, 0.0);
  EXPECT_GT(brake.x, 0.0);
  // The acceleration follows the command through the lag, within the jerk limit.
  BicycleState go;
  go = model.step(go, {3.0, 0.0}, 0.1);
  EXPECT_GT(go.acceleration, 0.0);
  EXPECT_LE(go.acceleration, 8.37 * 0.1 + 1e-9);
  EXPECT_THROW(model.step(go, {}, 0.0), std::invalid_argument);
}

TEST(Controllers, TrackAStraightReferenceAt10MetresPerSecond) {
  const Trajectory ref = reference(10.0, 25.0);
  BicycleState start;
  start.speed = 10;
  start.y = 0.3;  // starts 0.3 m beside the line
  for (const std::string name : {"lqr_pid", "pure_pursuit"}) {
    const double rms = trackingRms(name, ref, start, 20.0, 0.0);
    EXPECT_LT(rms, 0.2) << name;
    EXPECT_GT(rms, 0.0) << name;  // the offset is corrected, not ignored
  }
  EXPECT_LT(trackingRms("perfect_tracking", ref, BicycleState{0, 0, 0, 10, 0, 0}, 20.0, 0.0), 1e-9);
}

TEST(Controllers, TrackA30MetreRadiusCurve) {
  const Trajectory ref = reference(10.0, 25.0, 30.0);
  BicycleState start;
  start.speed = 10;
  for (const std::string name : {"lqr_pid", "pure_pursuit"}) {
    EXPECT_LT(trackingRms(name, ref, start, 18.0, 30.0), 0.5) << name;
  }
}

TEST(Controllers, HoldTheReferenceSpeedAndStop) {
  Trajectory ref = reference(8.0, 25.0);
  auto c = makeController("lqr_pid");
  BicycleState s;
  s.speed = 4;
  for (double t = 0; t < 10; t += 0.1) s = c->step(s, ref, t, 0.1);
  EXPECT_NEAR(s.speed, 8.0, 0.3);
  for (auto& p : ref.points) p.v = 0.0;  // a reference at rest
  c->reset();
  for (double t = 0; t < 10; t += 0.1) s = c->step(s, ref, t, 0.1);
  EXPECT_LT(s.speed, 0.05);
}

// A plan that pulls away gently from rest (0.29 m/s^2: 0.06 m/s at 0.2 s, 0.29 m/s at 1 s), made
// afresh from the ego's state every 0.1 s as the closed loop replans. With the stop decided 0.2 s
// ahead (the default) the plan's speed there stays under the stopping speed at every replan and
// the ego never moves; decided one tracking horizon (1 s) ahead, as nuPlan does, it pulls away.
double creepFromRest(ControllerParams params) {
  auto c = makeController("lqr_pid", params);
  BicycleState s;
  for (double t = 0; t < 3.0 - 1e-9; t += 0.1) {
    Trajectory ref;
    for (int k = 0; k <= 30; ++k) {
      const double tau = 0.1 * k, a = 0.29;
      TrajectoryPoint p;
      p.t = t + tau;
      p.v = s.speed + a * tau;
      p.x = s.x + s.speed * tau + 0.5 * a * tau * tau;
      ref.points.push_back(p);
    }
    s = c->step(s, ref, t, 0.1);
  }
  return s.x;
}

TEST(Controllers, AStopDecidedOneTrackingHorizonAheadFreesAPlanThatPullsAwayGently) {
  EXPECT_LT(creepFromRest({}), 1e-6);
  ControllerParams nuplan_horizon;
  nuplan_horizon.stopping_lookahead_s = 1.0;
  EXPECT_GT(creepFromRest(nuplan_horizon), 1.0);
}

TEST(Controllers, RegistryListsEveryController) {
  const auto names = controllerNames();
  for (const char* n : {"lqr_pid", "pure_pursuit", "perfect_tracking"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
    EXPECT_EQ(makeController(n)->name(), n);
  }
  OCCLOOP_EXPECT_THROW_WITH(makeController("pid"), std::invalid_argument, "unknown controller 'pid'", "lqr_pid");
  EXPECT_THROW(interpolateReference(Trajectory{}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace occloop
