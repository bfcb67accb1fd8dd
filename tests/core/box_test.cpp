#include "core/geometry/box.hpp"

#include <gtest/gtest.h>

#include "core/geometry/camera.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

Box3D makeBox() {
  Box3D b;
  b.center = {10, 5, 1};
  b.size = {4, 2, 1.5};  // l, w, h
  b.rotation = quaternionFromYaw(M_PI / 2);
  return b;
}

TEST(Box3D, NuScenesSizeIsWidthLengthHeight) {
  const Eigen::Vector3d lwh = Box3D::sizeFromNuScenes({1.9, 4.6, 1.7});
  EXPECT_DOUBLE_EQ(lwh.x(), 4.6);
  EXPECT_DOUBLE_EQ(lwh.y(), 1.9);
  const auto wlh = Box3D::sizeToNuScenes(lwh);
  EXPECT_DOUBLE_EQ(wlh[0], 1.9);
  EXPECT_DOUBLE_EQ(wlh[1], 4.6);
}

TEST(Box3D, CornersFollowTheDevkitOrder) {
  const Box3D b = makeBox();
  const auto c = b.corners();
  // Yaw 90 deg: the box's +x (length) points along world +y. Corner 0 = (+l/2, +w/2, +h/2).
  OCCLOOP_EXPECT_VEC_NEAR(Eigen::Vector3d(c.col(0)), Eigen::Vector3d(10 - 1, 5 + 2, 1.75), 1e-12);
  // Corner 6 = (-l/2, -w/2, -h/2).
  OCCLOOP_EXPECT_VEC_NEAR(Eigen::Vector3d(c.col(6)), Eigen::Vector3d(10 + 1, 5 - 2, 0.25), 1e-12);
  const auto bev = b.bevCorners();
  OCCLOOP_EXPECT_VEC_NEAR(Eigen::Vector2d(bev.col(0)), Eigen::Vector2d(9, 7), 1e-12);  // front-left
}

TEST(Box3D, ContainsIsInclusive) {
  const Box3D b = makeBox();
  EXPECT_TRUE(b.contains({10, 5, 1}));
  EXPECT_TRUE(b.contains({10, 7, 1}));        // on the front face
  EXPECT_TRUE(b.contains({10.999, 3.001, 0.251}));  // just inside a corner
  EXPECT_FALSE(b.contains({10, 7.01, 1}));
  EXPECT_FALSE(b.contains({11.5, 5, 1}));     // beyond the half width
}

TEST(Box3D, TransformedMovesCentreRotationAndVelocity) {
  Box3D b = makeBox();
  b.velocity = {0, 3, 0};
  const SE3 t(quaternionFromYaw(-M_PI / 2), Eigen::Vector3d(1, 0, 0));
  const Box3D out = b.transformed(t);
  OCCLOOP_EXPECT_VEC_NEAR(out.center, Eigen::Vector3d(1 + 5, -10, 1), 1e-12);
  EXPECT_NEAR(out.yaw(), 0.0, 1e-12);
  OCCLOOP_EXPECT_VEC_NEAR(out.velocity, Eigen::Vector3d(3, 0, 0), 1e-12);
  for (int i = 0; i < 8; ++i) {
    OCCLOOP_EXPECT_VEC_NEAR(Eigen::Vector3d(out.corners().col(i)), t * Eigen::Vector3d(b.corners().col(i)), 1e-9);
  }
}

TEST(PinholeCamera, ProjectsAndRejectsPointsBehind) {
  PinholeCamera cam;
  cam.intrinsic << 1000, 0, 800, 0, 1000, 450, 0, 0, 1;
  const auto p = cam.project({1, -0.5, 10});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->pixel.x(), 900, 1e-9);
  EXPECT_NEAR(p->pixel.y(), 400, 1e-9);
  EXPECT_NEAR(p->depth, 10, 1e-12);
  EXPECT_FALSE(cam.project({0, 0, -1}));
  const Eigen::Vector3d ray = cam.rayThrough(p->pixel);
  OCCLOOP_EXPECT_VEC_NEAR(ray, Eigen::Vector3d(1, -0.5, 10).normalized(), 1e-12);
  const PinholeCamera half = cam.scaled(0.5);
  EXPECT_EQ(half.width, 800);
  EXPECT_NEAR(half.project({1, -0.5, 10})->pixel.x(), 450, 1e-9);
}

}  // namespace
}  // namespace occloop
