// Occupancy -> LiDAR segmentation in OccNet's convention, on a hand-built volume whose answer the
// test works out: the point-to-voxel rule (bounds included, indices clipped), the points left out
// (outside the grid, ignored ground truth, predicted free) and the IoU with OccNet's epsilon.

#include "perception/metrics/lidarseg_metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/classes/class_tables.hpp"
#include "perception/metrics/occupancy_metrics.hpp"

namespace occloop {
namespace {

std::uint8_t category(std::string_view name) {
  const auto& names = lidarseg::kCategoryNames;
  return static_cast<std::uint8_t>(std::find(names.begin(), names.end(), name) - names.begin());
}

TEST(LidarSegFromOccupancy, ScoresPointsByTheirVoxelAsOccNetsTool) {
  const VoxelGridSpec g = VoxelGridSpec::fromRange({0, 0, 0}, {4, 4, 2}, {1, 1, 1});
  OccupancyVolume pred(g, VolumeFrame::Lidar, ClassScheme::OpenOcc);
  pred.setLabel(0, 0, 0, openocc::kCar);
  pred.setLabel(1, 0, 0, openocc::kCar);
  pred.setLabel(3, 0, 0, openocc::kManmade);
  Eigen::Matrix3Xf points(3, 6);
  points.col(0) << 0.5f, 0.5f, 0.5f;   // car on car: TP car
  points.col(1) << 1.5f, 0.5f, 0.5f;   // truck on car: FN truck, FP car
  points.col(2) << 2.5f, 0.5f, 0.5f;   // car on free: left out
  points.col(3) << 4.0f, 0.5f, 0.5f;   // on the bound: kept, clipped into voxel 3: TP manmade
  points.col(4) << 4.01f, 0.5f, 0.5f;  // beyond it: dropped
  points.col(5) << 0.5f, 1.5f, 0.5f;   // noise: ignored
  const std::vector<std::uint8_t> labels = {category("vehicle.car"), category("vehicle.truck"), category("vehicle.car"),
                                            category("static.manmade"), category("vehicle.car"), category("noise")};
  LidarSegFromOccupancy m;
  m.add(points, labels, pred);
  EXPECT_EQ(m.scored(), 3);
  EXPECT_EQ(m.predictedFree(), 1);
  EXPECT_EQ(m.outside(), 1);
  EXPECT_EQ(m.ignored(), 1);
  EXPECT_DOUBLE_EQ(m.iou(openocc::kCar), 1.0 / (2.0 + kOpenOccEpsilon));
  EXPECT_DOUBLE_EQ(m.iou(openocc::kTruck), 0.0);
  EXPECT_DOUBLE_EQ(m.iou(openocc::kManmade), 1.0 / (1.0 + kOpenOccEpsilon));
  // The plain mean over the 16 classes: the 13 absent ones count 0.
  EXPECT_DOUBLE_EQ(m.meanIoU(), (1.0 / (2.0 + kOpenOccEpsilon) + 1.0 / (1.0 + kOpenOccEpsilon)) / 16.0);
  EXPECT_THROW(m.add(points, {1, 2}, pred), std::invalid_argument);
  EXPECT_THROW(m.add(points, labels, pred.withScheme(ClassScheme::Occ3D)), std::invalid_argument);
}

}  // namespace
}  // namespace occloop
