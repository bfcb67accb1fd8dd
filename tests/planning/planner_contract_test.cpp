// Every registered planner through the same sequence of inputs.

#include <gtest/gtest.h>

#include <cmath>

#include "planning/planners/planner.hpp"
#include "tests/planning/planning_scenes.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

class PlannerContract : public ::testing::TestWithParam<std::string> {};

PlanningInput withBoxes(const std::vector<Box3D>& boxes, double speed, Command command) {
  SceneEstimate s;
  s.boxes = boxes;
  PlanningInput in;
  in.ego.speed = speed;
  in.command = command;
  in.bev = makeRasterizer("boxes")->rasterize(s, BevGridSpec::stp3());
  in.boxes = boxes;
  for (double x = -5.0; x <= 60.0; x += 2.0) in.route_centreline.push_back({x, 0.0});  // straight on
  for (int k = 1; k <= 6; ++k) in.expert_future.emplace_back(0.5 * k, speed * 0.5 * k, 0.0);  // a log's: straight on
  return in;
}

void expectWellFormed(const Plan& plan, const std::string& what) {
  ASSERT_EQ(plan.trajectory.size(), 6u) << what;
  EXPECT_TRUE(plan.trajectory.allFinite()) << what;
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(plan.trajectory.points[k].t, 0.5 * (k + 1), 1e-9) << what;
    EXPECT_GE(plan.trajectory.points[k].v, 0.0) << what;
  }
}

bool costBased(const std::string& name) { return name == "sampling" || name == "ompl_curves"; }
bool keepsClearAhead(const std::string& name) { return costBased(name) || name == "pdm_closed"; }

TEST_P(PlannerContract, EmptySceneObstacleAheadObstacleLeftAndNaN) {
  const auto planner = makePlanner(GetParam());
  EXPECT_EQ(planner->name(), GetParam());

  // Empty scene: well-formed and deterministic.
  const PlanningInput empty = withBoxes({}, 6.0, Command::Forward);
  const Plan a = planner->plan(empty), b = planner->plan(empty);
  expectWellFormed(a, "empty");
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(a.trajectory.points[k].x, b.trajectory.points[k].x);
    EXPECT_EQ(a.trajectory.points[k].y, b.trajectory.points[k].y);
  }

  // Obstacle ahead: cost-based planners keep clear of it.
  const std::vector<Box3D> ahead = {testing::carBox(15, 0)};
  const Plan blocked = planner->plan(withBoxes(ahead, 6.0, Command::Forward));
  expectWellFormed(blocked, "obstacle ahead");
  if (keepsClearAhead(GetParam())) {
    EXPECT_EQ(testing::footprintOverlap(testing::boxLayer(ahead), BevGridSpec::stp3(), blocked.trajectory), 0.f);
  }

  // Obstacle on the left with command LEFT: the plan comes from the left candidates and stays clear.
  const std::vector<Box3D> left = {testing::carBox(10, 4.5)};
  const Plan turn = planner->plan(withBoxes(left, 6.0, Command::Left));
  expectWellFormed(turn, "obstacle left");
  if (costBased(GetParam())) {
    EXPECT_NE(std::find(turn.allowed.begin(), turn.allowed.end(), turn.chosen), turn.allowed.end());
    EXPECT_GT(turn.selected.points.back().y, blocked.selected.points.back().y - 1e-6);
    EXPECT_EQ(testing::footprintOverlap(testing::boxLayer(left), BevGridSpec::stp3(), turn.trajectory), 0.f);
  }

  // NaN in the ego state: invalid_argument naming the field.
  PlanningInput bad = empty;
  bad.ego.speed = std::nan("");
  try {
    planner->plan(bad);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ego.speed"), std::string::npos) << e.what();
  }
  bad = empty;
  bad.ego.yaw_rate = std::numeric_limits<double>::infinity();
  EXPECT_THROW(planner->plan(bad), std::invalid_argument);
  bad = empty;
  bad.bev.obstacle.pop_back();
  EXPECT_THROW(planner->plan(bad), std::invalid_argument);
  // A planner that follows the route says so when there is none.
  bad = empty;
  bad.route_centreline.clear();
  if (planner->needsRouteCentreline()) {
    OCCLOOP_EXPECT_THROW_WITH(planner->plan(bad), std::invalid_argument, "route centreline");
  } else {
    expectWellFormed(planner->plan(bad), "no route");
  }
  // A planner that drives the logged future says so when there is none.
  bad = empty;
  bad.expert_future.clear();
  if (planner->needsExpertFuture()) {
    OCCLOOP_EXPECT_THROW_WITH(planner->plan(bad), std::invalid_argument, "logged future");
  } else {
    expectWellFormed(planner->plan(bad), "no logged future");
  }
}

TEST(LogFuturePlanner, PlansTheLoggedFutureAndStandsWhereTheLogEnds) {
  PlanningInput in = withBoxes({}, 4.0, Command::Forward);
  in.expert_future = {{0.5, 2.0, 0.0}, {1.0, 4.0, 1.0}, {1.5, 4.0, 1.0}};
  const Plan plan = makePlanner("log_future")->plan(in);
  expectWellFormed(plan, "log future");
  EXPECT_DOUBLE_EQ(plan.trajectory.points[1].x, 4.0);
  EXPECT_DOUBLE_EQ(plan.trajectory.points[1].y, 1.0);
  EXPECT_NEAR(plan.trajectory.points[1].yaw, std::atan2(1.0, 2.0), 1e-12);
  EXPECT_NEAR(plan.trajectory.points[0].v, 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(plan.trajectory.points[2].v, 0.0);  // stood still in the log
  EXPECT_DOUBLE_EQ(plan.trajectory.points[5].x, 4.0);  // the log ends: it stands at the last pose
  EXPECT_DOUBLE_EQ(plan.trajectory.points[5].v, 0.0);
  // Logged poses behind the ego (it overran the log's stop): it stands where it is.
  in.expert_future = {{0.5, -0.7, 0.0}, {1.0, -0.7, 0.0}};
  const Plan overran = makePlanner("log_future")->plan(in);
  for (const auto& p : overran.trajectory.points) {
    EXPECT_DOUBLE_EQ(p.x, 0.0);
    EXPECT_DOUBLE_EQ(p.v, 0.0);
  }
}

std::vector<std::string> plannerNames() {
  registerBuiltinPlanners();
  return plannerRegistry().names();
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, PlannerContract, ::testing::ValuesIn(plannerNames()),
                         [](const auto& param_info) { return param_info.param; });

TEST(PlannerRegistry, ListsTheBuiltins) {
  const auto names = plannerNames();
  for (const char* n : {"sampling", "ompl_curves", "constant_velocity", "stop", "pdm_closed", "log_future"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
}

}  // namespace
}  // namespace occloop
