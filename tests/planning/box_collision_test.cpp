#include "planning/collision/box_collision.hpp"

#include <gtest/gtest.h>

namespace occloop {
namespace {

Box3D box(double x, double y, double yaw, double l = 4.084, double w = 1.85) {
  Box3D b;
  b.center = {x, y, 0.8};
  b.size = {l, w, 1.6};
  b.rotation = quaternionFromYaw(yaw);
  return b;
}

TEST(BoxCollision, SeparatedOverlappingAndRotated) {
  const Box3D ego = box(0, 0, 0);
  EXPECT_FALSE(boxesCollide(ego, box(5, 0, 0)));
  EXPECT_NEAR(boxDistance(ego, box(5, 0, 0)), 5 - 4.084, 1e-6);
  EXPECT_TRUE(boxesCollide(ego, box(4.0, 0, 0)));
  EXPECT_DOUBLE_EQ(boxDistance(ego, box(4.0, 0, 0)), 0.0);
  // A box 2.5 m to the side clears when aligned; rotated by 90 deg its 4.084 m length reaches back.
  EXPECT_FALSE(boxesCollide(ego, box(0, 2.5, 0)));
  EXPECT_TRUE(boxesCollide(ego, box(0, 2.5, M_PI / 2)));
}

}  // namespace
}  // namespace occloop
