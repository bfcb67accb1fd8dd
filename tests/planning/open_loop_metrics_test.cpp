// Every metric convention on hand-built cases whose answers are worked out here.

#include "planning/metrics/open_loop_metrics.hpp"

#include <gtest/gtest.h>

namespace occloop {
namespace {

Trajectory line(double v, double lateral_per_step = 0.0, double lateral0 = 0.0) {
  Trajectory t;
  for (int k = 0; k < 6; ++k) {
    t.points.push_back({0.5 * (k + 1), v * 0.5 * (k + 1), lateral0 + lateral_per_step * (k + 1), 0.0, v});
  }
  return t;
}

std::vector<std::vector<float>> block(double x0, double x1, double y0, double y1) {
  const BevGridSpec g = BevGridSpec::stp3();
  std::vector<float> layer(g.numCells(), 0.f);
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const auto c = g.centerOf(i, j);
      if (c.x() > x0 && c.x() < x1 && c.y() > y0 && c.y() < y1) layer[g.flatIndex(i, j)] = 1.f;
    }
  }
  return std::vector<std::vector<float>>(6, layer);
}

// The nuScenes LIDAR_TOP: 0.94 m ahead of the rear axle, rotated -90 deg (its +y points forward).
SE3 lidar() { return SE3(quaternionFromYaw(-M_PI / 2), Eigen::Vector3d(0.94, 0, 1.84)); }

TEST(OpenLoopMetrics, L2UnderEachConvention) {
  OpenLoopMetricInput in;
  in.gt = line(4.0);
  in.plan = line(4.0, 0.5);  // drifts 0.5 m sideways per step
  in.obstacles = block(0, 0, 0, 0);
  in.ego_from_lidar = lidar();
  const StepMetrics stp3 = stepMetrics(in, "stp3"), uniad = stepMetrics(in, "uniad"), any = stepMetrics(in, "any");
  EXPECT_NEAR(stp3.l2[0], 0.5, 1e-9);
  EXPECT_NEAR(l2At(stp3, 1.0, "stp3"), (0.5 + 1.0) / 2, 1e-9);
  EXPECT_NEAR(l2At(stp3, 3.0, "stp3"), (0.5 + 1.0 + 1.5 + 2.0 + 2.5 + 3.0) / 6, 1e-9);
  EXPECT_NEAR(l2At(uniad, 1.0, "uniad"), 1.0, 1e-9);
  EXPECT_NEAR(l2At(uniad, 3.0, "uniad"), 3.0, 1e-9);
  EXPECT_NEAR(l2At(any, 2.0, "any"), (0.5 + 1.0 + 1.5 + 2.0) / 4, 1e-9);
  EXPECT_THROW(stepMetrics(in, "vad"), std::invalid_argument);
}

// An obstacle 10-12 m ahead; the plan drives into it at 4 m/s, the GT stops.
TEST(OpenLoopMetrics, CollisionRatesByConvention) {
  OpenLoopMetricInput in;
  in.plan = line(4.0);  // rear axle at x = 2, 4, ..., 12
  in.gt = line(0.0);
  in.obstacles = block(10, 12, -1, 1);
  in.ego_from_lidar = lidar();
  // stp3 box: LiDAR origin at x + 0.94, box centre 0.5 m further, 4.084 m long: it covers
  // [x - 0.6, x + 3.5]; the block's cells (centres 10.25 .. 11.75) are hit from x = 8 (steps 4, 5, 6).
  const StepMetrics m = stepMetrics(in, "stp3");
  EXPECT_EQ(m.collision, (std::vector<bool>{false, false, false, true, true, true}));
  EXPECT_DOUBLE_EQ(collisionAt(m, 1.0, "stp3"), 0.0);
  EXPECT_DOUBLE_EQ(collisionAt(m, 2.0, "stp3"), 0.25);
  EXPECT_DOUBLE_EQ(collisionAt(m, 3.0, "stp3"), 0.5);
  EXPECT_DOUBLE_EQ(collisionAt(m, 2.0, "uniad"), 1.0);
  EXPECT_DOUBLE_EQ(collisionAt(m, 1.5, "uniad"), 0.0);
  EXPECT_DOUBLE_EQ(collisionAt(stepMetrics(in, "any"), 2.0, "any"), 1.0);
  EXPECT_DOUBLE_EQ(collisionAt(stepMetrics(in, "any"), 1.5, "any"), 0.0);
  // Where the GT trajectory collides itself, the step does not count.
  in.gt = in.plan;
  EXPECT_DOUBLE_EQ(collisionAt(stepMetrics(in, "stp3"), 3.0, "stp3"), 0.0);
}

// A pose turned 90 deg next to an obstacle: the unrotated stp3 box misses it, the rotated box hits.
TEST(OpenLoopMetrics, OnlyAnyRotatesTheBox) {
  OpenLoopMetricInput in;
  in.plan = line(0.0);
  for (auto& p : in.plan.points) {
    p.x = 10;
    p.yaw = M_PI / 2;  // the ego faces +y; its rotated footprint spans y in [-0.6, 3.5], x in [9.1, 10.9]
  }
  in.gt = line(0.0);
  in.obstacles = block(9.5, 10.5, 3.0, 4.0);
  in.ego_from_lidar = lidar();
  EXPECT_DOUBLE_EQ(collisionAt(stepMetrics(in, "any"), 3.0, "any"), 1.0);
  // Unrotated, the stp3 box lies along x from the LiDAR origin and does not reach y = 3.
  EXPECT_DOUBLE_EQ(collisionAt(stepMetrics(in, "stp3"), 3.0, "stp3"), 0.0);
}

}  // namespace
}  // namespace occloop
