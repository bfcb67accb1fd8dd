#pragma once
// Occupancy -> LiDAR segmentation in OccNet's convention (the public code's
// tools/analysis_tools/occupancy2lidarseg.py with its SSCMetrics): each key-frame LiDAR point, in
// the volume's frame (OpenOcc v1: the LiDAR frame), takes the predicted class of its voxel,
// floor((p - min) / voxel size) clipped to the grid; points outside the grid's box (bounds
// included) are dropped; points whose ground truth (the lidarseg category mapped to the
// evaluation classes, then to OpenOcc's) is ignored, or whose predicted voxel is free, are left
// out. The IoU of a class is TP / (TP + FP + FN + kOpenOccEpsilon), mIoU the plain mean over the
// 16 classes (a class absent from both counts 0, as in the occupancy metric's openocc convention).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "core/grid/occupancy_volume.hpp"

namespace occloop {

class LidarSegFromOccupancy {
 public:
  static constexpr int kClasses = 16;  // OpenOcc's
  // One frame: `points` (3 x N, in the prediction's frame), their nuScenes lidarseg category
  // indices, and a predicted OpenOcc volume. Throws std::invalid_argument for another scheme or a
  // category count that is not the point count.
  void add(const Eigen::Matrix3Xf& points, const std::vector<std::uint8_t>& categories, const OccupancyVolume& prediction);

  double iou(int label) const;
  double meanIoU() const;
  std::int64_t scored() const { return scored_; }
  std::int64_t outside() const { return outside_; }          // beyond the grid
  std::int64_t ignored() const { return ignored_; }          // ground truth ignored
  std::int64_t predictedFree() const { return predicted_free_; }

 private:
  std::array<std::int64_t, kClasses> tp_{}, fp_{}, fn_{};
  std::int64_t scored_ = 0, outside_ = 0, ignored_ = 0, predicted_free_ = 0;
};

}  // namespace occloop
