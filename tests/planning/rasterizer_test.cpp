#include "planning/raster/rasterizer.hpp"

#include <gtest/gtest.h>

#include "core/formats/occupancy_io.hpp"
#include "tests/planning/planning_scenes.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

float cell(const BevLayers& b, int k, double x, double y) {
  const auto c = b.grid.cellOf({x, y});
  return b.obstacleLayer(k)[b.grid.flatIndex(c->x(), c->y())];
}

TEST(BoxesRasterizer, FillsFootprintsAndMovesThemWithVelocity) {
  SceneEstimate s;
  Box3D car = testing::carBox(10.1, 0);
  car.velocity = {4, 0, 0};
  s.boxes = {car, testing::carBox(-10, 5, 0, "movable_object.barrier")};
  const BevLayers b = makeRasterizer("boxes")->rasterize(s, BevGridSpec::stp3());
  EXPECT_EQ(b.steps, 7);
  EXPECT_EQ(cell(b, 0, 10.1, 0), 1.f);
  EXPECT_EQ(cell(b, 0, 12.0, 0.7), 1.f);
  EXPECT_EQ(cell(b, 0, 13.0, 0), 0.f);
  EXPECT_EQ(cell(b, 2, 14.0, 0), 1.f);  // t = 1 s: moved 4 m
  EXPECT_EQ(cell(b, 2, 10 - 2.5, 0), 0.f);
  EXPECT_EQ(cell(b, 0, -10, 5), 0.f);  // barriers are not in the vehicle + pedestrian subset
  RasterizerParams all;
  all.classes = "all";
  EXPECT_EQ(cell(makeRasterizer("boxes", all)->rasterize(s, BevGridSpec::stp3()), 0, -10, 5), 1.f);
  // A 4.5 x 1.9 box at a cell-aligned centre covers 9 x 4 cells.
  float sum = 0;
  for (int i = 0; i < b.cells(); ++i) sum += b.obstacle[i];
  EXPECT_EQ(sum, 9 * 4 + 0.f);
}

TEST(OccupancyRasterizer, HeightBandClassesFlowAndGround) {
  SceneEstimate s;
  OccupancyVolume v = testing::egoVolume();
  testing::fillVoxels(v, {9.9, -1, 0.2}, {12.1, 1, 1.5}, openocc::kCar);          // a car
  testing::fillVoxels(v, {20, -1, 2.6}, {22, 1, 4.0}, openocc::kManmade);         // a sign above the band
  testing::fillVoxels(v, {-20, 5, 0.3}, {-18, 6, 1.5}, openocc::kVegetation);     // a hedge
  testing::fillVoxels(v, {-50, -50, -0.8}, {50, 3, -0.2}, openocc::kDriveableSurface);
  testing::fillVoxels(v, {-50, 3.1, -0.8}, {50, 50, -0.2}, openocc::kSidewalk);
  auto& flow = v.enableFlow();
  for (std::size_t i = 0; i < flow.size(); ++i) {
    if (v.labels()[i] == openocc::kCar) flow[i] = {2.f, 0.f};
  }
  s.occupancy = v;
  const BevLayers b = makeRasterizer("occupancy")->rasterize(s, BevGridSpec::stp3());
  EXPECT_EQ(cell(b, 0, 11, 0), 1.f);
  EXPECT_EQ(cell(b, 2, 13.5, 0), 1.f);   // moved 2 m by t = 1 s
  EXPECT_EQ(cell(b, 2, 10.25, 0), 0.f);  // no longer there
  EXPECT_EQ(cell(b, 0, 21, 0), 0.f);     // above 2 m
  EXPECT_EQ(cell(b, 0, -19, 5.5), 0.f);  // vegetation is not in vehicle_pedestrian
  RasterizerParams full;
  full.classes = "full";
  const BevLayers f = makeRasterizer("occupancy", full)->rasterize(s, BevGridSpec::stp3());
  EXPECT_EQ(cell(f, 0, -19, 5.5), 1.f);
  EXPECT_EQ(cell(f, 6, -19, 5.5), 1.f);  // background stays
  // Ground: driveable_surface drivable, sidewalk not.
  const auto road = b.grid.cellOf({0, 0}), walk = b.grid.cellOf({0, 10});
  EXPECT_EQ(b.drivable[b.grid.flatIndex(road->x(), road->y())], 1.f);
  EXPECT_EQ(b.drivable[b.grid.flatIndex(walk->x(), walk->y())], 0.f);
  EXPECT_THROW(makeRasterizer("occupancy")->rasterize(SceneEstimate{}, BevGridSpec::stp3()), std::invalid_argument);
}

TEST(OccupancyRasterizer, ConvertsTheVolumeFrame) {
  // A LiDAR-frame volume: the LiDAR sits 1 m ahead of the rear axle, 1.8 m up, rotated by 90 deg.
  SceneEstimate s;
  OccupancyVolume v = testing::egoVolume();
  testing::fillVoxels(v, {-0.3, 4.7, -1.0}, {0.3, 5.3, -0.4}, openocc::kPedestrian);  // lidar z -1 .. -0.4
  s.occupancy = v;
  s.ego_from_occupancy = SE3(quaternionFromYaw(M_PI / 2), Eigen::Vector3d(1, 0, 1.8));
  const BevLayers b = makeRasterizer("occupancy")->rasterize(s, BevGridSpec::stp3());
  // Lidar (0, 5) -> ego (1 - 5, 0) = (-4, 0); height 0.8 .. 1.4 m is in the band.
  EXPECT_EQ(cell(b, 0, -4.1, 0.1), 1.f);
}

TEST(OccupancyRasterizer, RealOcc3dFrameGivesARoadAndObstacles) {
  const auto dir = testing::fixture("occ3d-1frame");
  if (!dir) GTEST_SKIP() << testing::fixtureMissingMessage("occ3d-1frame");
  SceneEstimate s;
  s.occupancy = readOcc3d(*dir / "labels.npz");
  RasterizerParams full;
  full.classes = "full";
  const BevLayers b = makeRasterizer("occupancy", full)->rasterize(s, BevGridSpec::stp3());
  float occupied = 0, drivable = 0;
  for (int i = 0; i < b.cells(); ++i) {
    occupied += b.obstacle[i];
    drivable += b.drivable[i] < 0.5f ? 0 : 1;
  }
  // Vegetation and buildings line the road; the cell under the ego is drivable and free.
  EXPECT_GT(occupied, 1000);
  EXPECT_LT(occupied, 0.5f * b.cells());
  EXPECT_EQ(cell(b, 0, 0.25, 0.25), 0.f);
  const auto c = b.grid.cellOf({0.25, 0.25});
  EXPECT_EQ(b.drivable[b.grid.flatIndex(c->x(), c->y())], 1.f);
}

TEST(SegmentationRasterizer, PassesMapsThroughAndChecksTheirGrid) {
  SceneEstimate s;
  BevSegmentation seg;
  seg.obstacle.assign(7 * seg.grid.numCells(), 0.f);
  seg.obstacle[3 * seg.grid.numCells() + 123] = 0.7f;
  s.segmentation = seg;
  const BevLayers b = makeRasterizer("segmentation")->rasterize(s, BevGridSpec::stp3());
  EXPECT_FLOAT_EQ(b.obstacleLayer(3)[123], 0.7f);
  s.segmentation->grid.resolution = 0.4;
  EXPECT_THROW(makeRasterizer("segmentation")->rasterize(s, BevGridSpec::stp3()), std::invalid_argument);
  EXPECT_THROW(makeRasterizer("lidar"), std::invalid_argument);
}

}  // namespace
}  // namespace occloop
