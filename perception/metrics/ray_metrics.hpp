#pragma once
// RayIoU (SparseOcc, "Fully Sparse 3D Occupancy Prediction"; the metric of the CVPR 2024
// occupancy challenge), as its reference code computes it (loaders/ray_metrics.py with the DVR
// ray caster), quirks included:
//
//  - Rays: 360 azimuths (1 degree) x 39 pitches, -(pi/2 - atan(k + 1)) for k = 0..9 and then
//    steps of the last gap while below 0.21 rad, the same ego-frame directions from every origin.
//  - Origins: the LiDAR origin of every key frame of the scene (past and future) in this frame's
//    ego frame, those with |x| < 39 and |y| < 39 m kept; more than 8 are cut to 8 by
//    round(linspace(0, n - 1, 8)).
//  - Casting (both volumes): Amanatides-Woo voxel traversal in voxel units from the origin's
//    voxel (included); the first voxel that is not free is the hit, its distance that at which the
//    ray leaves it (m); a ray that hits nothing reports the last voxel's label (free) and the
//    grid's exit distance. No camera mask; "others" counts as occupied.
//  - Scoring: rays whose ground truth hits nothing are dropped. A ray is a true positive of class
//    c at threshold t when both label it c and |d_pred - d_gt| < t; the IoU of c is
//    TP / (GT rays of c + predicted rays of c - TP), counted over the dataset; 0 / 0 is NaN and
//    left out of the means. RayIoU@t is the nanmean over the classes (free excluded: 16 for
//    OpenOcc, 17 for Occ3D with "others"), RayIoU the nanmean over thresholds x classes.
// The reference runs on the Occ3D grid (0.4 m, ego frame); any cubic-voxel grid is accepted here.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "core/geometry/transform.hpp"
#include "core/grid/occupancy_volume.hpp"

namespace occloop {

inline constexpr std::array<double, 3> kRayIoUThresholds = {1.0, 2.0, 4.0};  // m
inline constexpr double kRayOriginRange = 39.0;                            // m, |x| and |y|
inline constexpr int kRayMaxOrigins = 8;

// The reference's ray directions (unit vectors, ego frame), pitch-major.
std::vector<Eigen::Vector3d> rayIoUDirections();

// The ray origins of key frame `current` of a scene, in its ego frame: `global_from_lidar` holds
// every key frame's LiDAR pose, `global_from_ego` the current frame's ego pose.
std::vector<Eigen::Vector3d> rayIoUOrigins(const std::vector<SE3>& global_from_lidar, const SE3& global_from_ego);

struct VolumeRayHit {
  std::uint8_t label = 0;
  double distance_m = -1.0;  // -1: the ray never enters the grid
};
// One ray through a volume: `origin` (m) and `direction` (unit) in the volume's frame.
VolumeRayHit castRay(const OccupancyVolume& volume, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction);

class RayIoUAccumulator {
 public:
  explicit RayIoUAccumulator(ClassScheme scheme);
  // One frame: both volumes on one grid and scheme; origins and directions in their frame.
  // Throws std::invalid_argument for different grids or schemes, or non-cubic voxels.
  void add(const OccupancyVolume& ground_truth, const OccupancyVolume& prediction,
           const std::vector<Eigen::Vector3d>& origins, const std::vector<Eigen::Vector3d>& directions);

  ClassScheme scheme() const { return scheme_; }
  int classes() const { return classes_; }
  std::int64_t rays() const { return rays_; }  // scored rays (ground truth hit something)
  double iou(std::size_t threshold, int label) const;  // NaN for 0 / 0
  double rayIoU(std::size_t threshold) const;          // nanmean over the classes
  double rayIoU() const;                               // nanmean over thresholds x classes

 private:
  ClassScheme scheme_;
  int classes_;
  std::int64_t rays_ = 0;
  std::vector<std::int64_t> gt_count_, pred_count_;
  std::array<std::vector<std::int64_t>, kRayIoUThresholds.size()> tp_;
};

}  // namespace occloop
