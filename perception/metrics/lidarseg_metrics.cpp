#include "perception/metrics/lidarseg_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/classes/class_tables.hpp"
#include "perception/metrics/occupancy_metrics.hpp"

namespace occloop {

void LidarSegFromOccupancy::add(const Eigen::Matrix3Xf& points, const std::vector<std::uint8_t>& categories,
                                const OccupancyVolume& prediction) {
  if (prediction.scheme() != ClassScheme::OpenOcc) throw std::invalid_argument("LiDAR segmentation: the prediction is not in OpenOcc labels");
  if (static_cast<std::size_t>(points.cols()) != categories.size()) {
    throw std::invalid_argument("LiDAR segmentation: " + std::to_string(categories.size()) + " labels for " +
                                std::to_string(points.cols()) + " points");
  }
  const VoxelGridSpec& g = prediction.spec();
  const Eigen::Vector3d max = g.max();
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Eigen::Vector3d p = points.col(i).cast<double>();
    if ((p.array() < g.min.array()).any() || (p.array() > max.array()).any()) {
      ++outside_;
      continue;
    }
    const auto gt = lidarsegEvalToOpenOcc(lidarseg::toEvalLabel(categories[static_cast<std::size_t>(i)]));
    if (!gt) {
      ++ignored_;
      continue;
    }
    Eigen::Vector3i v;
    for (int a = 0; a < 3; ++a) {
      v[a] = std::clamp(static_cast<int>(std::floor((p[a] - g.min[a]) / g.voxel_size[a])), 0, g.dims[a] - 1);
    }
    const std::uint8_t pred = prediction.label(v.x(), v.y(), v.z());
    if (pred == prediction.freeLabel()) {
      ++predicted_free_;
      continue;
    }
    ++scored_;
    if (pred == *gt) {
      ++tp_[*gt];
    } else {
      ++fn_[*gt];
      if (pred < kClasses) ++fp_[pred];
    }
  }
}

double LidarSegFromOccupancy::iou(int c) const {
  const auto k = static_cast<std::size_t>(c);
  return static_cast<double>(tp_.at(k)) / (static_cast<double>(tp_[k] + fp_[k] + fn_[k]) + kOpenOccEpsilon);
}

double LidarSegFromOccupancy::meanIoU() const {
  double sum = 0.0;
  for (int c = 0; c < kClasses; ++c) sum += iou(c);
  return sum / kClasses;
}

}  // namespace occloop
