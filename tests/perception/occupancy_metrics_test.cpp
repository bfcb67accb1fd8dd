#include "perception/metrics/occupancy_metrics.hpp"

#include <gtest/gtest.h>

namespace occloop {
namespace {

TEST(OccupancyConfusion, HandComputedIoUs) {
  const auto spec = VoxelGridSpec::fromRange({0, 0, 0}, {4, 1, 1}, {1, 1, 1});
  OccupancyVolume gt(spec, VolumeFrame::Ego, ClassScheme::OpenOcc), pred = gt;
  // gt:   car car free truck ; pred: car free car truck
  gt.setLabel(0, 0, 0, openocc::kCar);
  gt.setLabel(1, 0, 0, openocc::kCar);
  gt.setLabel(3, 0, 0, openocc::kTruck);
  pred.setLabel(0, 0, 0, openocc::kCar);
  pred.setLabel(2, 0, 0, openocc::kCar);
  pred.setLabel(3, 0, 0, openocc::kTruck);
  OccupancyConfusion c(ClassScheme::OpenOcc);
  c.add(pred, gt);
  EXPECT_DOUBLE_EQ(c.iou(openocc::kCar), 1.0 / 3.0);  // TP 1, FP 1, FN 1
  EXPECT_DOUBLE_EQ(c.iou(openocc::kTruck), 1.0);
  EXPECT_TRUE(std::isnan(c.iou(openocc::kBus)));
  EXPECT_DOUBLE_EQ(c.meanIoU("openocc"), (1.0 / 3.0 + 1.0) / 2.0);
  EXPECT_DOUBLE_EQ(c.geometricIoU(), 2.0 / 4.0);  // TP 2 (x0, x3), FP 1 (x2), FN 1 (x1)
  // A camera mask that hides voxel 1 removes the false negative.
  gt.enableCameraMask(1)[spec.flatIndex(1, 0, 0)] = 0;
  OccupancyConfusion masked(ClassScheme::OpenOcc);
  masked.add(pred, gt);
  EXPECT_EQ(masked.voxelsCounted(), 3);
  EXPECT_DOUBLE_EQ(masked.iou(openocc::kCar), 0.5);
  EXPECT_THROW(masked.meanIoU("occ3d"), std::invalid_argument);
}

}  // namespace
}  // namespace occloop
