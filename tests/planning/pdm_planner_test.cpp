// The PDM-Closed-like planner: IDM behind a leader, the lateral offsets around an obstacle that
// reaches into the lane, the emergency brake when every proposal collides.

#include "planning/planners/pdm_planner.hpp"

#include <gtest/gtest.h>

#include "tests/planning/planning_scenes.hpp"

namespace occloop {
namespace {

using testing::straightRoad;

TEST(Idm, AcceleratesOnAFreeRoadAndBrakesCloseBehindAStoppedLeader) {
  const IdmParams p;
  EXPECT_NEAR(idmAcceleration(p, 0.0, 10.0, INFINITY, 0.0), p.max_accel, 1e-9);
  EXPECT_NEAR(idmAcceleration(p, 10.0, 10.0, INFINITY, 0.0), 0.0, 1e-9);
  EXPECT_LT(idmAcceleration(p, 10.0, 14.0, 10.0, 0.0), -3.0);  // 10 m behind a stopped car at 10 m/s
  // Following a leader at its own speed at a gap above the desired one: hardly any braking.
  EXPECT_GT(idmAcceleration(p, 10.0, 14.0, 40.0, 10.0), -0.2);
}

TEST(PdmPlanner, FollowsTheRouteAndStopsBehindAStoppedCar) {
  const PdmPlanner planner{PdmParams{}};
  const Plan free = planner.plan(straightRoad({}, 8.0));
  ASSERT_GE(free.chosen, 0);
  EXPECT_EQ(free.candidates.size(), 15);
  EXPECT_GT(free.trajectory.points.back().x, 20.0);
  EXPECT_LT(std::abs(free.trajectory.points.back().y), 1.2);
  const Plan blocked = planner.plan(straightRoad({testing::carBox(16, 0)}, 8.0));
  EXPECT_LT(blocked.trajectory.points.back().x, 16.0 - 2.25 - 3.5 + 0.5);  // its front stays behind the car's rear
  EXPECT_LT(blocked.trajectory.points.back().v, free.trajectory.points.back().v);
}

TEST(PdmPlanner, TakesAnOffsetPastAnObstacleReachingIntoTheLane) {
  const PdmPlanner planner{PdmParams{}};
  Box3D load = testing::carBox(20, -1.6);  // its left edge 0.65 m right of the centreline
  load.size = {4.0, 1.9, 1.0};
  const Plan p = planner.plan(straightRoad({load}, 8.0));
  ASSERT_GE(p.chosen, 0);
  EXPECT_GT(p.trajectory.points.back().y, 0.5) << "it should pass on the left offset";
  EXPECT_GT(p.trajectory.points.back().x, 20.0);
}

TEST(PdmPlanner, BrakesWhenEveryProposalCollides) {
  const PdmPlanner planner{PdmParams{}};
  const Plan p = planner.plan(straightRoad({testing::carBox(5.5, 0, 0.0), testing::carBox(5.5, 2.0), testing::carBox(5.5, -2.0)}, 10.0));
  EXPECT_EQ(p.chosen, -1);
  EXPECT_LT(p.trajectory.points.back().v, 1e-9);
}

}  // namespace
}  // namespace occloop
