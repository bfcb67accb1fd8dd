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

// ST-P3's footprint pattern on the 0.5 m grid: rows 97..104 (forward), columns 98..101.
TEST(OpenLoopMetrics, Stp3PatternIsTheThirtyTwoCellsOfItsCode) {
  const auto cells = stp3FootprintPattern(EgoFootprint{}, BevGridSpec::stp3());
  ASSERT_EQ(cells.size(), 32u);
  for (const auto& c : cells) {
    EXPECT_GE(c.x(), 97);
    EXPECT_LE(c.x(), 104);
    EXPECT_GE(c.y(), 98);
    EXPECT_LE(c.y(), 101);
  }
}

// skimage.draw.polygon keeps points on an edge or a vertex and drops negative indices.
TEST(OpenLoopMetrics, PolygonCellsFollowSkimage) {
  EXPECT_EQ(polygonCells({0, 2, 2, 0}, {0, 0, 2, 2}).size(), 9u);  // a 2 x 2 square: 3 x 3 points
  EXPECT_EQ(polygonCells({-1, 1, 1, -1}, {0, 0, 1, 1}).size(), 4u);  // rows 0 and 1 only
  EXPECT_EQ(polygonCells({0, 2, 0}, {0, 0, 2}).size(), 6u);          // a triangle with its hypotenuse
  EXPECT_EQ(polygonCells({0.5, 1.5, 1.5, 0.5}, {0.5, 0.5, 1.5, 1.5}).size(), 1u);
}

// Obstacles given in the LiDAR frame (the metric's own grid), one cell each.
OpenLoopMetricInput lidarCase(double lidar_x, double lidar_y, const std::vector<Eigen::Vector2i>& cells) {
  OpenLoopMetricInput in;
  in.ego_from_lidar = lidar();
  // A rear-axle pose whose LiDAR origin is at (lidar_x, lidar_y) of the current LiDAR frame (the
  // LiDAR rides 0.94 m ahead of every pose: LiDAR y = pose x, LiDAR x = -pose y).
  in.plan = line(0.0);
  for (auto& p : in.plan.points) {
    p.x = lidar_y;
    p.y = -lidar_x;
  }
  in.gt = line(0.0);
  for (auto& p : in.gt.points) p.x = -30;  // well away from everything
  const BevGridSpec g = BevGridSpec::stp3();
  std::vector<float> layer(g.numCells(), 0.f);
  for (const auto& c : cells) layer[g.flatIndex(c.x(), c.y())] = 1.f;
  in.obstacles = in.obstacles_lidar = std::vector<std::vector<float>>(6, layer);
  return in;
}

bool hitAt0(const OpenLoopMetricInput& in, const std::string& convention) { return stepMetrics(in, convention).collision[0]; }

// A pose 0.3 m ahead: the exact box spans forward [-1.24, 2.84] m, ST-P3's truncated pattern
// stays on the cells centred at -1.25 .. 2.25 m.
TEST(OpenLoopMetrics, Stp3TruncatesThePatternWhereTheExactBoxDoesNot) {
  // Cell (i, j) of the LiDAR grid has its centre at (-49.75 + 0.5 i, -49.75 + 0.5 j).
  const Eigen::Vector2i ahead(100, 105), behind(100, 97);  // forward centres 2.75 and -1.25 m
  EXPECT_TRUE(hitAt0(lidarCase(0.0, 0.3, {ahead}), "stp3_exact"));
  EXPECT_FALSE(hitAt0(lidarCase(0.0, 0.3, {ahead}), "stp3"));
  EXPECT_FALSE(hitAt0(lidarCase(0.0, 0.3, {behind}), "stp3_exact"));
  EXPECT_TRUE(hitAt0(lidarCase(0.0, 0.3, {behind}), "stp3"));
  // Columns run along -x for ST-P3 and +x for UniAD, and truncation floors the index: 0.3 m to
  // the right, ST-P3's columns (index offset -0.6) move a whole cell to x centres -0.25 .. 1.25,
  // UniAD's (+0.6) stay on -0.75 .. 0.75.
  const Eigen::Vector2i right(102, 100);  // x centre 1.25
  EXPECT_TRUE(hitAt0(lidarCase(0.3, 0.0, {right}), "stp3"));
  EXPECT_FALSE(hitAt0(lidarCase(0.3, 0.0, {right}), "uniad"));
  EXPECT_FALSE(hitAt0(lidarCase(0.3, 0.0, {right}), "stp3_exact"));  // the box reaches x = 1.225
}

// A pose 60 m ahead is off the grid: ST-P3 clips its cells to the border row, the exact box has
// no cell on the grid, the point metric drops the pose.
TEST(OpenLoopMetrics, Stp3ClipsOffGridPosesToTheBorder) {
  const OpenLoopMetricInput in = lidarCase(0.0, 60.0, {{100, 199}});
  EXPECT_TRUE(hitAt0(in, "stp3"));
  EXPECT_FALSE(hitAt0(in, "stp3_exact"));
  EXPECT_FALSE(stepMetrics(in, "stp3").point_collision[0]);
}

// The point metric (obj_col) truncates (p - bx) / dx: the first cell's centre is the origin of
// the index, so a pose 0.1 m left of a cell boundary is tested against the cell to its right.
TEST(OpenLoopMetrics, Stp3PointMetricUsesItsOwnCellRule) {
  const OpenLoopMetricInput holding = lidarCase(-0.1, 0.3, {{99, 100}});  // the cell that holds the pose
  const OpenLoopMetricInput right = lidarCase(-0.1, 0.3, {{100, 100}});
  EXPECT_FALSE(stepMetrics(holding, "stp3").point_collision[0]);
  EXPECT_TRUE(stepMetrics(right, "stp3").point_collision[0]);
  EXPECT_TRUE(stepMetrics(holding, "stp3_exact").point_collision.empty());  // a metric of the grid rule only
  // A GT box that collides at the step excludes it from the point metric too.
  OpenLoopMetricInput own = right;
  own.gt = own.plan;
  EXPECT_FALSE(stepMetrics(own, "stp3").point_collision[0]);
}

}  // namespace
}  // namespace occloop
