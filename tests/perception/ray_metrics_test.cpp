// RayIoU: the reference's rays and origins, the voxel traversal on hand-built volumes whose
// distances the test works out, the scoring of a two-frame case by hand, and the real Occ3D frame.

#include "perception/metrics/ray_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/classes/class_tables.hpp"
#include "core/formats/occupancy_io.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

// Occ3D's grid (0.4 m, [-40, 40]^2 x [-1, 5.4]): the point (0, 0, 1) is voxel (100, 100, 5)'s corner.
OccupancyVolume emptyOcc3d() { return OccupancyVolume(VoxelGridSpec::preset("occ3d"), VolumeFrame::Ego, ClassScheme::Occ3D); }

const Eigen::Vector3d kOrigin(0.0, 0.0, 1.0);
constexpr std::uint8_t kCar = 4, kTruck = 10;  // Occ3D labels

TEST(RayIoU, TheReferencesRaysAndOrigins) {
  const auto rays = rayIoUDirections();
  ASSERT_EQ(rays.size(), 39u * 360u);  // 10 pitches from atan, 29 more steps of the last gap up to 0.21 rad
  EXPECT_NEAR(rays.front().z(), -std::sqrt(0.5), 1e-12);  // -45 degrees, azimuth 0
  EXPECT_NEAR(rays.front().x(), std::sqrt(0.5), 1e-12);
  EXPECT_GT(std::asin(rays.back().z()), 0.21);
  for (const auto& r : rays) ASSERT_NEAR(r.norm(), 1.0, 1e-12);
  // 20 key frames 5 m apart; the current one at x = 20: those within 39 m are x = 0 .. 55
  // (12 frames), cut to 8 by round(linspace(0, 11, 8)) = 0 2 3 5 6 8 9 11.
  std::vector<SE3> lidar;
  for (int i = 0; i < 20; ++i) lidar.emplace_back(Eigen::Quaterniond::Identity(), Eigen::Vector3d(5.0 * i, 0, 1.8));
  const auto origins = rayIoUOrigins(lidar, SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(20, 0, 0)));
  ASSERT_EQ(origins.size(), 8u);
  const std::vector<double> x = {-20, -10, -5, 5, 10, 20, 25, 35};
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_DOUBLE_EQ(origins[i].x(), x[i]);
    EXPECT_DOUBLE_EQ(origins[i].z(), 1.8);
  }
  EXPECT_EQ(rayIoUOrigins({lidar[4], lidar[5]}, SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(20, 0, 0))).size(), 2u);
}

TEST(RayIoU, TheCastReportsTheHitVoxelsExitDistance) {
  OccupancyVolume v = emptyOcc3d();
  v.setLabel(120, 100, 5, kCar);  // x in [8.0, 8.4)
  VolumeRayHit hit = castRay(v, kOrigin, {1, 0, 0});
  EXPECT_EQ(hit.label, kCar);
  EXPECT_NEAR(hit.distance_m, 8.4, 1e-9);  // its far face
  // Nothing ahead: the last voxel (free) and the grid's exit, 40 m from the origin.
  hit = castRay(v, kOrigin, {0, 1, 0});
  EXPECT_EQ(hit.label, v.freeLabel());
  EXPECT_NEAR(hit.distance_m, 40.0, 1e-9);
  // Diagonally up at 45 degrees in x-z: the voxel (102, 100, 7) spans [0.8, 1.2) x [1.8, 2.2) in
  // x and z; the ray (t / sqrt 2, 0, 1 + t / sqrt 2) leaves it at x = 1.2, t = 1.2 sqrt 2.
  v.setLabel(102, 100, 7, kTruck);
  hit = castRay(v, kOrigin, Eigen::Vector3d(1, 0, 1).normalized());
  EXPECT_EQ(hit.label, kTruck);
  EXPECT_NEAR(hit.distance_m, 1.2 * std::sqrt(2.0), 1e-9);
  // The origin's own voxel counts: occupied, it is hit at once (its exit, one voxel ahead).
  v.setLabel(100, 100, 5, kTruck);
  hit = castRay(v, kOrigin, {1, 0, 0});
  EXPECT_EQ(hit.label, kTruck);
  EXPECT_NEAR(hit.distance_m, 0.4, 1e-9);
  // An origin outside the grid: the ray never enters.
  EXPECT_EQ(castRay(v, {0, 0, 10}, {1, 0, 0}).distance_m, -1.0);
}

// Frame 1, ray +x: GT car leaves at 8.4 m, the prediction's car at 9.6 m (1.2 m off: a TP at 2 and
// 4 m, not at 1 m). Frame 1, ray +y: the GT hits nothing (not scored, though the prediction has a
// car there). Frame 2, ray -x: GT truck at 8.0 m, predicted car at the same voxel (no TP).
// Car: TP 0 / 1 / 1, GT rays 1, predicted 2: IoU 0, 1/2, 1/2. Truck: GT 1, predicted 0: IoU 0.
// RayIoU@1 = 0, @2 = @4 = 1/4; RayIoU = (0 + 0 + 1/2 + 0 + 1/2 + 0) / 6 = 1/6.
TEST(RayIoU, ScoresClassAndDistanceAsTheReference) {
  OccupancyVolume gt1 = emptyOcc3d(), pred1 = emptyOcc3d(), gt2 = emptyOcc3d(), pred2 = emptyOcc3d();
  gt1.setLabel(120, 100, 5, kCar);
  pred1.setLabel(123, 100, 5, kCar);
  pred1.setLabel(100, 110, 5, kCar);
  gt2.setLabel(80, 100, 5, kTruck);
  pred2.setLabel(80, 100, 5, kCar);
  RayIoUAccumulator a(ClassScheme::Occ3D);
  a.add(gt1, pred1, {kOrigin}, {{1, 0, 0}, {0, 1, 0}});
  a.add(gt2, pred2, {kOrigin}, {{-1, 0, 0}});
  EXPECT_EQ(a.classes(), 17);  // Occ3D: others .. vegetation, free left out
  EXPECT_EQ(a.rays(), 2);
  EXPECT_DOUBLE_EQ(a.iou(0, kCar), 0.0);
  EXPECT_DOUBLE_EQ(a.iou(1, kCar), 0.5);
  EXPECT_DOUBLE_EQ(a.iou(2, kCar), 0.5);
  EXPECT_DOUBLE_EQ(a.iou(1, kTruck), 0.0);
  EXPECT_TRUE(std::isnan(a.iou(1, 1)));  // absent from both: left out of the means
  EXPECT_DOUBLE_EQ(a.rayIoU(0), 0.0);
  EXPECT_DOUBLE_EQ(a.rayIoU(1), 0.25);
  EXPECT_DOUBLE_EQ(a.rayIoU(2), 0.25);
  EXPECT_DOUBLE_EQ(a.rayIoU(), 1.0 / 6.0);
  OccupancyVolume open(VoxelGridSpec::preset("occ3d"), VolumeFrame::Ego, ClassScheme::OpenOcc);
  EXPECT_THROW(a.add(gt1, open, {kOrigin}, {{1, 0, 0}}), std::invalid_argument);
}

TEST(RayIoU, TheRealFrameAgainstItselfAndAgainstNothing) {
  const auto dir = testing::fixture("occ3d-1frame");
  if (!dir) GTEST_SKIP() << testing::fixtureMissingMessage("occ3d-1frame");
  const OccupancyVolume gt = readOcc3d(*dir / "labels.npz");
  const std::vector<Eigen::Vector3d> origins = {{0.986, 0.0, 1.84}};  // about nuScenes' LIDAR_TOP in the ego frame
  RayIoUAccumulator same(ClassScheme::Occ3D);
  same.add(gt, gt, origins, rayIoUDirections());
  EXPECT_GT(same.rays(), 5000);  // every downward ray, and the upward ones that meet something
  EXPECT_DOUBLE_EQ(same.rayIoU(), 1.0);  // every scored ray a TP at every threshold
  // An empty prediction: no class is predicted, every class the rays hit scores 0.
  RayIoUAccumulator nothing(ClassScheme::Occ3D);
  nothing.add(gt, emptyOcc3d(), origins, rayIoUDirections());
  EXPECT_DOUBLE_EQ(nothing.rayIoU(), 0.0);
  EXPECT_EQ(nothing.rays(), same.rays());
}

}  // namespace
}  // namespace occloop
