// The trivial occupancy predictors (perception/metrics/occupancy_baselines.hpp) on hand-built
// training volumes whose answers are worked out below.

#include "perception/metrics/occupancy_baselines.hpp"

#include <gtest/gtest.h>

#include "core/classes/class_tables.hpp"

namespace occloop {
namespace {

// A 3 x 1 x 3 grid (x, y, z): z 0 is the ground layer.
struct ThreeFrames {
  VoxelGridSpec spec = VoxelGridSpec::fromRange({0, 0, 0}, {3, 1, 3}, {1, 1, 1});
  std::vector<OccupancyVolume> volumes;
  ThreeFrames() {
    for (int f = 0; f < 3; ++f) {
      OccupancyVolume v(spec, VolumeFrame::Lidar, ClassScheme::OpenOcc);
      for (int x = 0; x < 3; ++x) v.setLabel(x, 0, 0, openocc::kDriveableSurface);
      if (f == 1) v.setLabel(0, 0, 0, openocc::kTerrain);  // one frame has terrain under voxel 0
      if (f != 1) v.setLabel(0, 0, 1, openocc::kCar);      // two frames have a car above it
      volumes.push_back(v);
    }
  }
};

TEST(OccupancyBaselines, MajorityTakesEachVoxelsMostFrequentLabel) {
  ThreeFrames t;
  OccupancyBaselineFit fit(t.spec, VolumeFrame::Lidar);
  for (const auto& v : t.volumes) fit.add(v);
  const OccupancyVolume m = fit.predict("majority");
  EXPECT_EQ(m.label(0, 0, 0), openocc::kDriveableSurface);  // 2 of 3
  EXPECT_EQ(m.label(0, 0, 1), openocc::kCar);               // 2 of 3
  EXPECT_EQ(m.label(1, 0, 1), m.freeLabel());
  EXPECT_EQ(m.label(2, 0, 2), m.freeLabel());
  // A tie (one car, one free over two frames) goes to the lower label, the car.
  OccupancyBaselineFit two(t.spec, VolumeFrame::Lidar);
  two.add(t.volumes[0]);
  two.add(t.volumes[1]);
  EXPECT_EQ(two.predict("majority").label(0, 0, 1), openocc::kCar);
}

TEST(OccupancyBaselines, GroundFillsTheGroundLayerWithItsCommonestClass) {
  ThreeFrames t;
  OccupancyBaselineFit fit(t.spec, VolumeFrame::Lidar);
  for (const auto& v : t.volumes) fit.add(v);
  const OccupancyVolume g = fit.predict("ground");
  for (int x = 0; x < 3; ++x) EXPECT_EQ(g.label(x, 0, 0), openocc::kDriveableSurface);  // 8 of the layer's 9
  EXPECT_EQ(g.label(0, 0, 1), g.freeLabel());  // no car: only ground
  EXPECT_EQ(g.frame(), VolumeFrame::Lidar);
}

TEST(OccupancyBaselines, ClearErrors) {
  ThreeFrames t;
  OccupancyBaselineFit fit(t.spec, VolumeFrame::Lidar);
  EXPECT_THROW(fit.predict("majority"), std::logic_error);
  EXPECT_THROW(fit.add(OccupancyVolume(VoxelGridSpec::fromRange({0, 0, 0}, {2, 1, 3}, {1, 1, 1}), VolumeFrame::Lidar,
                                       ClassScheme::OpenOcc)),
               std::invalid_argument);
  EXPECT_THROW(fit.add(OccupancyVolume(t.spec, VolumeFrame::Lidar, ClassScheme::Occ3D)), std::invalid_argument);
  fit.add(t.volumes[0]);
  EXPECT_THROW(fit.predict("median"), std::invalid_argument);
}

// The coarse oracle: a pedestrian in one fine voxel of a 2 x 2 x 2 block. Through the coarse grid by
// the majority it is gone; by foreground priority the whole block comes back a pedestrian (8 fine
// voxels); the free and the rest are as they were.
TEST(CoarseOracle, IsTheGroundTruthThroughTheCoarseGridAndBack) {
  const auto fine = VoxelGridSpec::fromRange({0, 0, 0}, {4, 4, 2}, {1, 1, 1});
  OccupancyVolume gt(fine, VolumeFrame::Ego, ClassScheme::OpenOcc);
  gt.setLabel(0, 0, 0, openocc::kPedestrian);
  for (int x = 2; x < 4; ++x) {
    for (int y = 2; y < 4; ++y) {
      for (int z = 0; z < 2; ++z) gt.setLabel(x, y, z, openocc::kManmade);  // a whole coarse voxel
    }
  }
  const Eigen::Vector3i dims(2, 2, 1);
  const OccupancyVolume majority = coarseOracle(gt, dims, ResampleRule{});
  EXPECT_TRUE(majority.spec().sameGrid(fine));
  EXPECT_EQ(majority.classCounts()[openocc::kPedestrian], 0);
  EXPECT_EQ(majority.classCounts()[openocc::kManmade], 8);
  ResampleRule priority;
  priority.kind = ResampleRule::Kind::ForegroundPriority;
  const OccupancyVolume kept = coarseOracle(gt, dims, priority);
  EXPECT_EQ(kept.classCounts()[openocc::kPedestrian], 8);
  EXPECT_EQ(kept.classCounts()[openocc::kManmade], 8);
  EXPECT_EQ(kept.numOccupied(), 16);
}

}  // namespace
}  // namespace occloop
