#include "core/grid/voxel_grid.hpp"

#include <gtest/gtest.h>

#include <random>

#include "core/grid/occupancy_volume.hpp"
#include "core/grid/voxel_traversal.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

TEST(VoxelGridSpec, PresetsMatchTheReference) {
  const auto v1 = VoxelGridSpec::preset("openocc_v1");
  EXPECT_EQ(v1.dims, Eigen::Vector3i(200, 200, 16));
  OCCLOOP_EXPECT_VEC_NEAR(v1.min, Eigen::Vector3d(-50, -50, -5), 1e-12);
  OCCLOOP_EXPECT_VEC_NEAR(v1.max(), Eigen::Vector3d(50, 50, 3), 1e-12);
  const auto o3 = VoxelGridSpec::preset("occ3d");
  EXPECT_EQ(o3.dims, Eigen::Vector3i(200, 200, 16));
  OCCLOOP_EXPECT_VEC_NEAR(o3.max(), Eigen::Vector3d(40, 40, 5.4), 1e-9);
  EXPECT_TRUE(o3.sameGrid(VoxelGridSpec::preset("openocc_v2")));
  EXPECT_FALSE(o3.sameGrid(v1));
  OCCLOOP_EXPECT_THROW_WITH(VoxelGridSpec::preset("kitti"), std::invalid_argument, "kitti", "openocc_v1", "occ3d");
}

TEST(VoxelGridSpec, FlatIndexIsTheOpenOccOne) {
  const auto s = VoxelGridSpec::preset("openocc_v1");
  EXPECT_EQ(s.flatIndex(3, 7, 2), 2 * 40000 + 7 * 200 + 3);
  EXPECT_EQ(s.unflatten(2 * 40000 + 7 * 200 + 3), Eigen::Vector3i(3, 7, 2));
  EXPECT_EQ(s.numVoxels(), 640000);
}

TEST(VoxelGridSpec, PointIndexRoundTrip) {
  const auto s = VoxelGridSpec::preset("occ3d");
  const Eigen::Vector3i i(17, 150, 3);
  const auto back = s.indexOf(s.centerOf(i));
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, i);
  EXPECT_EQ(*s.indexOf({-40.0, -40.0, -1.0}), Eigen::Vector3i(0, 0, 0));  // min corner inside
  EXPECT_FALSE(s.indexOf({40.0, 0, 0}));                                  // max excluded
  EXPECT_FALSE(s.indexOf({0, 0, -1.01}));
  EXPECT_FALSE(s.indexOf({std::nan(""), 0, 0}));
  OCCLOOP_EXPECT_VEC_NEAR(s.centerOf({0, 0, 0}), Eigen::Vector3d(-39.8, -39.8, -0.8), 1e-12);
}

TEST(BevGridSpec, Stp3GridHasItsFirstCellCentreAtMinus49_75) {
  const BevGridSpec g = BevGridSpec::stp3();
  EXPECT_EQ(g.nx, 200);
  OCCLOOP_EXPECT_VEC_NEAR(g.centerOf(0, 0), Eigen::Vector2d(-49.75, -49.75), 1e-12);
  EXPECT_EQ(*g.cellOf({0.1, -0.1}), Eigen::Vector2i(100, 99));
  EXPECT_FALSE(g.cellOf({50.0, 0}));
}

TEST(OccupancyVolume, CountsAndResamplesByMajority) {
  const auto fine = VoxelGridSpec::fromRange({0, 0, 0}, {4, 4, 2}, {1, 1, 1});
  OccupancyVolume v(fine, VolumeFrame::Ego, ClassScheme::OpenOcc);
  // The 2x2x2 block of coarse voxel (0,0,0): 4 cars, 1 truck, 3 free -> car.
  v.setLabel(0, 0, 0, openocc::kCar);
  v.setLabel(1, 0, 0, openocc::kCar);
  v.setLabel(0, 1, 0, openocc::kCar);
  v.setLabel(1, 1, 0, openocc::kCar);
  v.setLabel(0, 0, 1, openocc::kTruck);
  // Coarse voxel (1,0,0): 4 trucks and 4 free -> a tie, which the occupied label wins.
  for (int x = 2; x < 4; ++x) {
    for (int y = 0; y < 2; ++y) v.setLabel(x, y, 1, openocc::kTruck);
  }
  // Coarse voxel (1,1,0): one car among 7 free -> free.
  v.setLabel(3, 3, 1, openocc::kCar);
  EXPECT_EQ(v.numOccupied(), 10);
  EXPECT_EQ(v.classCounts()[openocc::kCar], 5);
  const auto coarse = VoxelGridSpec::fromRange({0, 0, 0}, {4, 4, 2}, {2, 2, 2});
  const auto r = v.resampled(coarse, VolumeFrame::Ego, SE3());
  EXPECT_EQ(r.label(0, 0, 0), openocc::kCar);
  EXPECT_EQ(r.label(1, 0, 0), openocc::kTruck);
  EXPECT_EQ(r.label(1, 1, 0), openocc::kFree);
  EXPECT_EQ(r.numOccupied(), 2);
  // A shift by one coarse voxel moves the block.
  const auto shifted = v.resampled(coarse, VolumeFrame::Ego, SE3(Eigen::Quaterniond::Identity(), {2, 0, 0}));
  EXPECT_EQ(shifted.label(1, 0, 0), openocc::kCar);
  EXPECT_EQ(shifted.label(0, 0, 0), openocc::kFree);
  EXPECT_EQ(shifted.numOccupied(), 1);  // the truck block moved out of the grid
}

// Foreground priority: a car in 1 of a coarse voxel's 8 fine voxels (12.5% of its samples) keeps
// it a car where the majority makes it free; below the threshold, or for a background class, the
// majority rules.
TEST(OccupancyVolume, ForegroundPriorityKeepsASmallObjectThatTheMajorityDrops) {
  const auto fine = VoxelGridSpec::fromRange({0, 0, 0}, {4, 2, 2}, {1, 1, 1});
  OccupancyVolume v(fine, VolumeFrame::Ego, ClassScheme::OpenOcc);
  v.setLabel(1, 1, 1, openocc::kPedestrian);  // coarse voxel (0,0,0)
  v.setLabel(2, 0, 0, openocc::kVegetation);  // coarse voxel (1,0,0): one background voxel
  const auto coarse = VoxelGridSpec::fromRange({0, 0, 0}, {4, 2, 2}, {2, 2, 2});
  EXPECT_EQ(v.resampled(coarse, VolumeFrame::Ego, SE3()).label(0, 0, 0), openocc::kFree);
  ResampleRule rule;
  rule.kind = resampleRuleKindFromString("foreground_priority");
  const auto kept = v.resampled(coarse, VolumeFrame::Ego, SE3(), rule);
  EXPECT_EQ(kept.label(0, 0, 0), openocc::kPedestrian);
  EXPECT_EQ(kept.label(1, 0, 0), openocc::kFree);  // background keeps the majority rule
  rule.min_foreground_fraction = 0.2;
  EXPECT_EQ(v.resampled(coarse, VolumeFrame::Ego, SE3(), rule).label(0, 0, 0), openocc::kFree);
  EXPECT_THROW(resampleRuleKindFromString("mode"), std::invalid_argument);
}

// A coarse grid made of whole blocks of the fine one (no motion) counts each fine voxel's votes
// once instead of sampling: the labels are the sampling's, for both rules, with the target
// reaching past the source (free there), and the flow the same average. The sampling path is
// taken with a rotation of 1e-5 rad, which moves no sample across a fine voxel's face.
TEST(OccupancyVolume, WholeBlockResamplingGivesTheSamplingsLabelsAndFlow) {
  const auto fine = VoxelGridSpec::fromRange({-5, -5, -2}, {5, 5, 2}, {0.5, 0.5, 0.5});
  OccupancyVolume v(fine, VolumeFrame::Lidar, ClassScheme::OpenOcc);
  auto& flow = v.enableFlow();
  std::mt19937 rng(5);
  for (std::size_t i = 0; i < v.labels().size(); ++i) {  // regions of 3 x 3 x 3 fine voxels, across the coarse faces
    const Eigen::Vector3i c = fine.unflatten(std::int64_t(i)) / 3;
    std::mt19937 region(static_cast<unsigned>(c.x() * 7919 + c.y() * 104729 + c.z() * 13));
    const auto u = (region() + rng() % 8) % 100;  // a few voxels of a region differ
    v.labels()[i] = u < 40 ? openocc::kFree : u < 55 ? openocc::kDriveableSurface : static_cast<std::uint8_t>(u % 10);
    if (v.labels()[i] < 10) flow[i] = {float(rng() % 7) - 3.0f, float(rng() % 5) - 2.0f};
  }
  const auto coarse = VoxelGridSpec::fromRange({-6, -6, -2}, {6, 6, 2}, {2, 2, 1});
  const SE3 tilted(Eigen::Quaterniond(Eigen::AngleAxisd(1e-5, Eigen::Vector3d::UnitZ())), Eigen::Vector3d::Zero());
  ResampleRule priority;
  priority.kind = ResampleRule::Kind::ForegroundPriority;
  for (const ResampleRule& rule : {ResampleRule{}, priority}) {
    const auto blocks = v.resampled(coarse, VolumeFrame::Lidar, SE3(), rule);
    const auto sampled = v.resampled(coarse, VolumeFrame::Lidar, tilted, rule);
    EXPECT_EQ(blocks.labels(), sampled.labels());
    EXPECT_GT(blocks.numOccupied(), 20);
    EXPECT_EQ(blocks.label(0, 0, 0), openocc::kFree);  // wholly outside the fine grid
    for (std::size_t i = 0; i < blocks.labels().size(); ++i) {
      EXPECT_NEAR(blocks.flow()[i].x(), sampled.flow()[i].x(), 1e-3) << i;
      EXPECT_NEAR(blocks.flow()[i].y(), sampled.flow()[i].y(), 1e-3) << i;
    }
  }
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

TEST(VoxelTraversal, VisitsTheCrossedVoxelsInOrderAndStopsAtTheSegmentsEnd) {
  const VoxelGridSpec g = VoxelGridSpec::fromRange({0, 0, 0}, {4, 4, 1}, {1, 1, 1});
  std::vector<std::int64_t> seen;
  auto record = [&](std::int64_t f) {
    seen.push_back(f);
    return true;
  };
  // Along x through the middle of row y = 1, from outside the grid to x = 2.5.
  traverseVoxels(g, {-1.0, 1.5, 0.5}, {1.0, 0.0, 0.0}, 3.5, record);
  EXPECT_EQ(seen, (std::vector<std::int64_t>{g.flatIndex(0, 1, 0), g.flatIndex(1, 1, 0), g.flatIndex(2, 1, 0)}));
  // A diagonal crosses one face at a time; a visitor that returns false stops the walk.
  seen.clear();
  traverseVoxels(g, {0.5, 0.2, 0.5}, {1.0, 1.0, 0.0}, 10.0, record);
  // x = 1 comes at t 0.5, y = 1 at t 0.8, x = 2 at 1.5, y = 2 at 1.8, ...
  std::vector<std::int64_t> diagonal;
  for (const auto& [x, y] : std::vector<std::pair<int, int>>{{0, 0}, {1, 0}, {1, 1}, {2, 1}, {2, 2}, {3, 2}, {3, 3}}) {
    diagonal.push_back(g.flatIndex(x, y, 0));
  }
  EXPECT_EQ(seen, diagonal);
  seen.clear();
  int calls = 0;
  traverseVoxels(g, {0.5, 0.5, 0.5}, {1.0, 0.0, 0.0}, 10.0, [&](std::int64_t) { return ++calls < 2; });
  EXPECT_EQ(calls, 2);
  // A segment that misses the grid visits nothing.
  traverseVoxels(g, {0.5, 5.5, 0.5}, {1.0, 0.0, 0.0}, 10.0, record);
  EXPECT_TRUE(seen.empty());
}

}  // namespace
}  // namespace occloop
