#pragma once
// What a planner sees: the ego state, the high-level command, an optional target, an optional
// learned feature, and the BEV layers of the scene for t = 0, 0.5, ..., 3.0 s. Everything is in
// the ego frame of the current key frame (x forward, y left, origin at the rear-axle midpoint).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/geometry/box.hpp"
#include "core/grid/voxel_grid.hpp"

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

// A plain float tensor handed to learned refiners untouched (e.g. a front-camera or BEV feature).
struct FeatureMap {
  std::string kind;                  // "front_camera", "bev", "bev_stack"
  std::vector<std::int64_t> shape;   // e.g. {C, H, W}
  std::vector<float> data;
};

// The time-indexed BEV stack. Layer k of `obstacle` is the occupancy at t = k * dt.
struct BevLayers {
  BevGridSpec grid;
  int steps = 7;  // t = 0 .. 3.0 s
  double dt = 0.5;
  std::vector<float> obstacle;      // steps * cells, in [0, 1]
  std::vector<float> drivable;      // cells, 1 = drivable
  std::vector<float> lane_divider;  // cells, 1 = divider

  static BevLayers empty(const BevGridSpec& grid = BevGridSpec::stp3(), int steps = 7, double dt = 0.5);
  std::int64_t cells() const { return grid.numCells(); }
  float* obstacleLayer(int k) { return obstacle.data() + k * cells(); }
  const float* obstacleLayer(int k) const { return obstacle.data() + k * cells(); }
  // Throws std::invalid_argument when sizes disagree with the grid.
  void validate() const;
};

struct PlanningInput {
  EgoState ego;
  Command command = Command::Forward;
  std::optional<Eigen::Vector2d> target;  // none by default, as in ST-P3's nuScenes setup
  BevLayers bev;
  std::optional<FeatureMap> feature;
  std::vector<Box3D> boxes;  // obstacle boxes (ego frame) where the representation has them

  // Throws std::invalid_argument naming the first non-finite field ("ego.speed", ...).
  void validate() const;
};

}  // namespace occloop
