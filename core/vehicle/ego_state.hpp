#pragma once
// What the loop knows of the ego itself at time t, in the ego frame (x forward, y left): its
// motion state, and the route ahead as a high-level command (and, where the loop has one, the
// route's centreline). Both loops put these in the Observation; planners read them from
// PlanningInput.

#include <Eigen/Core>
#include <optional>
#include <string_view>
#include <vector>

namespace occloop {

// LEFT means a final lateral offset y >= 2 m, RIGHT y <= -2 m (the ST-P3 rule in a y-left frame).
enum class Command { Left, Forward, Right };
std::string_view toString(Command c);
Command commandFromString(std::string_view name);  // "left" | "forward" | "right"
// The ST-P3 ground-truth command from a trajectory's final lateral offset.
Command commandFromFinalOffset(double final_y, double threshold_m = 2.0);

struct EgoState {
  double speed = 0.0;         // m/s, along +x
  double acceleration = 0.0;  // m/s^2
  double yaw_rate = 0.0;      // rad/s
  std::optional<double> steering_angle;  // rad (front-wheel angle), where CAN data has it
};

struct Route {
  Command command = Command::Forward;
  std::vector<Eigen::Vector2d> centreline;  // ego frame, ahead of the ego; empty where unknown
  // The plan the ego is following, made at the last replan, as (t s from now, x, y) in the ego
  // frame; empty where the loop has none (log replay, the first replan).
  std::vector<Eigen::Vector3d> previous_plan;
  // The logged ego's future from now as (t s, x, y) in the ego frame, where the loop replays a log
  // (the log_future planner drives it); empty elsewhere.
  std::vector<Eigen::Vector3d> expert_future;
};

}  // namespace occloop
