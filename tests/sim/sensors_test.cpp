#include <gtest/gtest.h>

#include "core/classes/class_tables.hpp"
#include "sim/sensors/camera_render.hpp"
#include "core/grid/camera_visibility.hpp"
#include "sim/sensors/lidar_sim.hpp"
#include "sim/sensors/observation_cameras.hpp"
#include "sim/sensors/ray_caster.hpp"
#include "sim/sensors/sensor_rig.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

WorldPart wall(double x, double y, double length, double width, double height, std::uint8_t label = openocc::kManmade) {
  WorldPart p;
  p.box.center = {x, y, 0.5 * height};
  p.box.size = {length, width, height};
  p.label = label;
  p.lidarseg = label == openocc::kManmade ? 28 : 17;
  p.intensity = 100.f;
  return p;
}

TEST(RayScene, HitsTheNearestBoxOrTheGround) {
  GroundMap ground({-100, -100}, {100, 100}, 0.5, openocc::kDriveableSurface);
  const RayScene scene({wall(20, 0, 1, 10, 5), wall(30, 0, 1, 10, 5), wall(0, 40, 4, 4, 2)}, &ground, 4.0);
  const auto h = scene.cast({0, 0, 1}, {1, 0, 0}, 100);
  ASSERT_TRUE(h);
  EXPECT_NEAR(h->distance, 19.5, 1e-9);
  EXPECT_EQ(h->part, 0);
  const auto back = scene.cast({50, 0, 1}, {-1, 0, 0}, 100);  // from outside the bucket grid
  ASSERT_TRUE(back);
  EXPECT_NEAR(back->distance, 19.5, 1e-9);
  EXPECT_EQ(back->part, 1);
  const Eigen::Vector3d down = Eigen::Vector3d(1, 0, -1).normalized();
  const auto g = scene.cast({0, 0, 1}, down, 100);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->part, -1);
  EXPECT_NEAR(g->distance, std::sqrt(2.0), 1e-9);
  EXPECT_EQ(g->lidarseg, 24);
  EXPECT_FALSE(scene.cast({0, 0, 1}, {0, -1, 0}, 100));  // nothing that way, no ground either
  EXPECT_FALSE(scene.cast({0, 0, 1}, {1, 0, 0}, 10));    // beyond the range
}

TEST(LidarSim, SweepHasNuScenesDensityAndCountsPointsOnObjects) {
  GroundMap ground({-100, -100}, {100, 100}, 0.5, openocc::kDriveableSurface);
  const RayScene scene({wall(15, 0, 4.5, 1.9, 1.6, openocc::kCar), wall(0, 25, 60, 1, 6)}, &ground);
  const LidarSpec spec;
  const SE3 world_from_lidar(quaternionFromYaw(0.0), Eigen::Vector3d(0, 0, 1.84));
  const LidarSweep a = simulateLidar(scene, spec, world_from_lidar, 3), b = simulateLidar(scene, spec, world_from_lidar, 3);
  EXPECT_EQ(a.rays, 32 * 1084);
  // Most downward beams reach the ground within range: nuScenes sweeps hold ~34k points.
  EXPECT_GT(a.cloud.size(), 12000u);
  EXPECT_EQ(a.cloud.size(), b.cloud.size());
  EXPECT_EQ(a.cloud.xyz, b.cloud.xyz);  // the same seed gives the same sweep
  int on_car = 0, on_wall = 0;
  for (std::size_t i = 0; i < a.cloud.size(); ++i) {
    on_car += a.part[i] == 0;
    on_wall += a.part[i] == 1;
    EXPECT_LE(a.cloud.xyz.col(i).cast<double>().norm(), spec.max_range_m + 0.2);
  }
  EXPECT_GT(on_car, 50);
  EXPECT_GT(on_wall, 200);
  // Rings 0-31; the top beams (up to +10.67 deg) see only sky above the 6 m wall.
  EXPECT_EQ(*std::min_element(a.cloud.ring.begin(), a.cloud.ring.end()), 0);
  EXPECT_GE(*std::max_element(a.cloud.ring.begin(), a.cloud.ring.end()), 28);
  EXPECT_LE(*std::max_element(a.cloud.ring.begin(), a.cloud.ring.end()), 31);
}

TEST(CameraVisibility, SeenVoxelsAreMarkedAndThoseBehindAWallAreNot) {
  OccupancyVolume v(VoxelGridSpec::preset("occ3d"), VolumeFrame::Ego, ClassScheme::OpenOcc);
  // A wall 10 m ahead, 0.4 m thick, 8 m wide, 4 m high.
  for (int z = 0; z < 16; ++z) {
    for (int y = 0; y < 200; ++y) {
      for (int x = 0; x < 200; ++x) {
        const Eigen::Vector3d c = v.spec().centerOf({x, y, z});
        if (std::abs(c.x() - 10.2) < 0.2 && std::abs(c.y()) < 4 && c.z() < 3) v.setLabel(x, y, z, openocc::kManmade);
      }
    }
  }
  const SensorRig rig = SensorRig::load(testing::projectRoot() / "configs" / "sensors" / "nuscenes_rig.yaml");
  std::vector<PinholeCamera> cams;
  for (const auto& c : rig.cameras) cams.push_back(c.camera());
  markCameraVisibility(v, cams, SE3(), 8);
  const auto& m = v.cameraMask();
  auto at = [&](double x, double y, double z) { return m[v.spec().flatIndex(*v.spec().indexOf({x, y, z}))]; };
  EXPECT_EQ(at(5.0, 0.0, 1.5), 1);   // free air between the front camera and the wall
  EXPECT_EQ(at(10.2, 0.0, 1.5), 1);  // the wall's face
  EXPECT_EQ(at(14.0, 0.0, 1.0), 0);  // behind the wall
  EXPECT_EQ(at(-10.0, 0.0, 1.5), 1); // the back camera sees behind the ego
  EXPECT_EQ(at(14.0, 0.0, 5.0), 1);  // above the wall's top
}

TEST(SensorRig, ReadsTheNuScenesRig) {
  const SensorRig rig = SensorRig::load(testing::projectRoot() / "configs" / "sensors" / "nuscenes_rig.yaml");
  ASSERT_EQ(rig.cameras.size(), 6u);
  EXPECT_EQ(rig.cameras[0].channel, "CAM_FRONT");
  const PinholeCamera front = rig.cameras[0].camera();
  // The front camera looks along the ego's +x: a point 10 m ahead projects near the image centre.
  const auto px = front.project(front.ego_from_camera.inverse() * Eigen::Vector3d(10, 0, 1.5));
  ASSERT_TRUE(px);
  EXPECT_NEAR(px->pixel.x(), 816, 30);
  EXPECT_NEAR(rig.lidar.egoFromLidar().translation().z(), 1.84, 1e-3);
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

TEST(CameraRender, ObjectsSkyAndGroundLandWhereTheyShould) {
  GroundMap ground({-100, -100}, {100, 100}, 0.5, openocc::kDriveableSurface);
  WorldPart car;
  car.box.center = {12, 0, 0.8};
  car.box.size = {4.5, 1.9, 1.6};
  car.label = openocc::kCar;
  const RayScene scene({car}, &ground);
  const SensorRig rig = SensorRig::load(testing::projectRoot() / "configs" / "sensors" / "nuscenes_rig.yaml");
  const PinholeCamera cam = rig.cameras[0].camera(0.25);  // CAM_FRONT, 400 x 225
  const CameraImages img = renderCamera(scene, cam, cam.ego_from_camera);
  ASSERT_EQ(img.rgb.width, 400);
  ASSERT_EQ(img.rgb.height, 225);
  // The car's rear face at 9.75 m: where its centre projects the image shows the car.
  const auto px = cam.project(cam.ego_from_camera.inverse() * Eigen::Vector3d(9.75, 0, 0.8));
  ASSERT_TRUE(px);
  const int u = static_cast<int>(px->pixel.x()), v = static_cast<int>(px->pixel.y());
  const std::size_t at = static_cast<std::size_t>(v) * 400 + u;
  EXPECT_EQ(img.semantic[at], openocc::kCar);
  EXPECT_NEAR(img.depth[at], 9.75 - 1.70, 0.3);  // z-depth from the camera 1.70 m ahead of the axle
  EXPECT_EQ(img.semantic[5 * 400 + 200], 255);    // sky at the top
  EXPECT_EQ(img.semantic[220 * 400 + 20], openocc::kDriveableSurface);  // road at the bottom
  // Sky is bluer than the road.
  const auto sky = img.rgb.get(200, 5), road = img.rgb.get(20, 220);
  EXPECT_GT(sky[2], road[2]);
}

// A camera source's images in the closed loop: the rig's cameras at the request's size, the world
// and the actors in view, and each image's projection from the ego frame showing where things are.
TEST(ObservationCameras, RenderTheRequestAtItsSizeWithProjectionsFromTheEgo) {
  World world{GroundMap({-100, -100}, {100, 100}, 0.5, openocc::kDriveableSurface), {}, {}, {}, {}};
  World walled = world;
  walled.objects.push_back({"wall", "static.manmade", {wall(-5, 10, 1, 10, 3)}, {}, {}});  // 15 m behind the ego
  const SensorRig rig = SensorRig::load(testing::projectRoot() / "configs" / "sensors" / "nuscenes_rig.yaml");
  CameraRequest request{{"CAM_FRONT", "CAM_BACK"}, 200, 112};
  const ObservationCameras cameras(world, rig, request);
  ActorShape car;
  car.parts.push_back(wall(22, 10, 4.5, 1.9, 1.6, openocc::kCar));  // the ego is at (10, 10), facing +x
  Observation o;
  o.global_from_ego = SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(10, 10, 0));
  cameras.render(o, {car});
  ASSERT_EQ(o.cameras.size(), 2u);
  EXPECT_EQ(o.cameras[1].channel, "CAM_BACK");
  EXPECT_EQ(o.cameras[0].image.width, 200);
  EXPECT_EQ(o.cameras[0].image.height, 112);
  EXPECT_TRUE(o.ego_from_lidar.matrix().isApprox(rig.lidar.egoFromLidar().matrix()));
  // Where the car's rear face projects, the front image differs from a render without the car.
  const Eigen::Vector4d p = o.cameras[0].img_from_ego * Eigen::Vector4d(12 - 2.25, 0, 0.8, 1);
  ASSERT_GT(p.z(), 0);
  const int u = static_cast<int>(p.x() / p.z()), v = static_cast<int>(p.y() / p.z());
  ASSERT_TRUE(u >= 0 && u < 200 && v >= 0 && v < 112);
  EXPECT_NEAR(u, 100, 8);  // straight ahead
  Observation empty = o;
  cameras.render(empty, {});
  EXPECT_NE(o.cameras[0].image.get(u, v), empty.cameras[0].image.get(u, v));
  EXPECT_EQ(o.cameras[0].image.get(5, 5), empty.cameras[0].image.get(5, 5));  // the sky is the same
  // The world's own objects are in view too: the wall behind shows in the back camera's centre.
  Observation behind = empty;
  ObservationCameras(walled, rig, request).render(behind, {});
  EXPECT_NE(behind.cameras[1].image.get(100, 56), empty.cameras[1].image.get(100, 56));
  OCCLOOP_EXPECT_THROW_WITH(ObservationCameras(world, rig, CameraRequest{{"CAM_SIDE"}, 20, 10}), std::invalid_argument,
                            "no camera CAM_SIDE");
  OCCLOOP_EXPECT_THROW_WITH(ObservationCameras(world, rig, CameraRequest{{"CAM_FRONT"}, 0, 10}), std::invalid_argument,
                            "no image size");
}

}  // namespace
}  // namespace occloop
