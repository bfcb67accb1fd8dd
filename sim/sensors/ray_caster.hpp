#pragma once
// Ray casting against the world's boxes and the ground plane: the hot path of the simulated
// LiDAR and cameras. Parts are bucketed in a uniform grid over the ground plane; a ray walks the
// grid cells it crosses (2-D DDA) and tests the parts listed there with a slab test in each box's
// frame, stopping once the next cell starts beyond the nearest hit.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "sim/world/world.hpp"

namespace occloop {

struct RayHit {
  double distance = 0.0;
  int part = -1;  // index into the scene's parts; -1 = the ground
  std::uint8_t label = 0;      // OpenOcc class
  std::uint8_t lidarseg = 0;   // nuScenes lidarseg category
  float intensity = 0.f;
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();  // world frame, facing the ray's origin
};

class RayScene {
 public:
  // `ground` may be null (no ground plane). The scene keeps a pointer to it.
  RayScene(std::vector<WorldPart> parts, const GroundMap* ground, double cell_size = 4.0);

  std::optional<RayHit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range) const;
  const std::vector<WorldPart>& parts() const { return parts_; }

 private:
  struct PackedBox {
    Eigen::Matrix3d local_from_world;
    Eigen::Vector3d center, half;
  };
  // On a hit, t becomes the entry distance and axis the local axis of the entry face.
  bool intersect(const PackedBox& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double& t, int& axis) const;

  std::vector<WorldPart> parts_;
  std::vector<PackedBox> boxes_;
  const GroundMap* ground_;
  double cell_ = 4.0;
  Eigen::Vector2d min_ = Eigen::Vector2d::Zero();
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> cells_;
};

// The ground's lidarseg category for an OpenOcc ground label.
std::uint8_t groundLidarseg(std::uint8_t openocc_label);

}  // namespace occloop
