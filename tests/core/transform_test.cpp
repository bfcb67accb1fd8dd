#include "core/geometry/transform.hpp"

#include <gtest/gtest.h>

#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

TEST(Transform, QuaternionIsReadAndWrittenWxyz) {
  // 90 degrees about z: w = cos(45), z = sin(45).
  const double h = std::sqrt(0.5);
  const Eigen::Quaterniond q = quaternionFromWxyz({h, 0, 0, h});
  EXPECT_NEAR(yawOf(q), M_PI / 2, 1e-12);
  const auto wxyz = quaternionToWxyz(q);
  EXPECT_NEAR(wxyz[0], h, 1e-12);
  EXPECT_NEAR(wxyz[3], h, 1e-12);
  OCCLOOP_EXPECT_VEC_NEAR(q * Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 1e-12);
}

TEST(Transform, ComposeAndInverse) {
  const SE3 a(quaternionFromYaw(0.3), Eigen::Vector3d(1, 2, 3));
  const SE3 b(Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized())),
              Eigen::Vector3d(-4, 0.5, 2));
  const Eigen::Vector3d p(0.2, -1.5, 7.0);
  OCCLOOP_EXPECT_VEC_NEAR((a * b) * p, a * (b * p), 1e-12);
  OCCLOOP_EXPECT_VEC_NEAR(a.inverse() * (a * p), p, 1e-12);
  EXPECT_TRUE((a * a.inverse()).isApprox(SE3()));
  const Eigen::Matrix4d m = a.matrix() * b.matrix();
  EXPECT_LE((m - (a * b).matrix()).norm(), 1e-12);
  Eigen::Matrix3Xd pts(3, 2);
  pts.col(0) = p;
  pts.col(1) = -p;
  const Eigen::Matrix3Xd out = a.transformPoints(pts);
  OCCLOOP_EXPECT_VEC_NEAR(Eigen::Vector3d(out.col(1)), a * Eigen::Vector3d(-p), 1e-12);
}

TEST(Transform, YawWrapsAndSe2MatchesSe3) {
  EXPECT_NEAR(wrapAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrapAngle(0.5), 0.5, 1e-12);
  const SE2 a(1, 2, 0.4), b(-3, 1, 2.9);
  const SE3 a3 = a.toSE3(), b3 = b.toSE3();
  const SE2 ab = a * b;
  const SE2 ab_from_3d = (a3 * b3).toSE2();
  EXPECT_NEAR(ab.x(), ab_from_3d.x(), 1e-12);
  EXPECT_NEAR(ab.y(), ab_from_3d.y(), 1e-12);
  EXPECT_NEAR(ab.yaw(), ab_from_3d.yaw(), 1e-12);
  const Eigen::Vector2d p(0.5, -2);
  OCCLOOP_EXPECT_VEC_NEAR(a.inverse() * (a * p), p, 1e-12);
}

TEST(Transform, NuScenesFieldsBuildSensorToEgo) {
  // A LIDAR_TOP-like calibration: 0.94 m ahead, 1.84 m up, rotated -90 deg about z.
  const SE3 ego_from_lidar = SE3::fromNuScenes({0.94, 0.0, 1.84}, {std::sqrt(0.5), 0, 0, -std::sqrt(0.5)});
  // The LiDAR's +y axis points forward in the ego frame.
  OCCLOOP_EXPECT_VEC_NEAR(ego_from_lidar * Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(1.94, 0, 1.84), 1e-12);
}

}  // namespace
}  // namespace occloop
