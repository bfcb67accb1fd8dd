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

#include "core/config/horizon.hpp"
#include "core/geometry/box.hpp"
#include "core/grid/voxel_grid.hpp"
#include "core/vehicle/ego_state.hpp"

namespace occloop {

// A plain float tensor handed to learned refiners untouched (e.g. a front-camera or BEV feature).
struct FeatureMap {
  std::string kind;                  // "front_camera", "bev", "bev_stack"
  std::vector<std::int64_t> shape;   // e.g. {C, H, W}
  std::vector<float> data;
};

// The time-indexed BEV stack. Layer k of `obstacle` is the occupancy at t = k * dt.
struct BevLayers {
  BevGridSpec grid;
  int steps = Horizon::kStp3Steps + 1;  // t = 0 .. 3.0 s
  double dt = Horizon::kStp3Dt;
  std::vector<float> obstacle;      // steps * cells, in [0, 1]
  std::vector<float> drivable;      // cells, 1 = drivable
  std::vector<float> lane_divider;  // cells, 1 = divider

  static BevLayers empty(const BevGridSpec& grid = BevGridSpec::stp3(), int steps = Horizon::kStp3Steps + 1,
                         double dt = Horizon::kStp3Dt);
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
  std::vector<Eigen::Vector2d> route_centreline;  // ego frame; empty where the loop has no route
  std::vector<Eigen::Vector3d> previous_plan;     // (t s from now, x, y), ego frame; Route::previous_plan
  std::vector<Eigen::Vector3d> expert_future;     // (t s from now, x, y), ego frame; Route::expert_future

  // Throws std::invalid_argument naming the first non-finite field ("ego.speed", ...).
  void validate() const;
};

}  // namespace occloop
