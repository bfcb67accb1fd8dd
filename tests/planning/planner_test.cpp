#include "planning/planners/planner.hpp"

#include <gtest/gtest.h>

#include "core/config/yaml_config.hpp"
#include "tests/planning/planning_scenes.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

PlanningInput inputFor(const SceneEstimate& scene, const std::string& rasterizer, double speed,
                       Command command = Command::Forward) {
  PlanningInput in;
  in.ego.speed = speed;
  in.command = command;
  in.bev = makeRasterizer(rasterizer)->rasterize(scene, BevGridSpec::stp3());
  in.boxes = scene.boxes;
  return in;
}

TEST(SamplingPlanner, AvoidsAnObstacleOnItsPath) {
  SceneEstimate scene;
  scene.boxes = {testing::carBox(14, 0)};
  const auto planner = makePlanner("sampling");
  const PlanningInput in = inputFor(scene, "boxes", 8.0);
  const Plan plan = planner->plan(in);
  ASSERT_EQ(plan.trajectory.size(), 6u);
  EXPECT_EQ(testing::footprintOverlap(testing::boxLayer(scene.boxes), in.bev.grid, plan.trajectory), 0.f);
  // It stays behind the car (its rear at x = 11.75; the ego front is 3.48 m ahead of the rear axle)...
  EXPECT_LT(plan.trajectory.points.back().x + 3.48, 11.75 + 0.5);
  // ...where without the obstacle the same planner drives past that spot.
  const Plan free = planner->plan(inputFor(SceneEstimate{}, "boxes", 8.0));
  EXPECT_GT(free.trajectory.points.back().x, 16.25);
  // The breakdown lists every term for every candidate, and the chosen one is the cheapest allowed.
  ASSERT_EQ(plan.costs.terms.size(), 6u);
  for (int i : plan.allowed) EXPECT_GE(plan.costs.total[i], plan.costs.total[plan.chosen]);
  float sum = 0;
  for (const auto& term : plan.costs.values) sum += term[plan.chosen];
  EXPECT_NEAR(sum, plan.costs.total[plan.chosen], 1e-3);
}

// The paper's point, in miniature: a truck parked across the kerb, its load (pipes at 1.0-1.5 m)
// sticking out 3 m past the rear of its body box into the ego's lane.
TEST(SamplingPlanner, OccupancySeesTheLoadThatTheBodyBoxLeavesOut) {
  SceneEstimate scene;
  Box3D body = testing::carBox(12, -5.5, M_PI / 2, "vehicle.truck");
  body.size = {6, 2.5, 3.5};  // x in [10.75, 13.25], y in [-8.5, -2.5]
  body.center.z() = 1.75;
  scene.boxes = {body};  // annotation policy `body`
  OccupancyVolume v = testing::egoVolume();
  testing::fillVoxels(v, {10.75, -8.5, 0.2}, {13.25, -2.5, 3.5}, openocc::kTruck);  // the body
  testing::fillVoxels(v, {11, -2.5, 1.0}, {13, 0.5, 1.5}, openocc::kTruck);         // the load
  scene.occupancy = v;
  OccupancyVolume load_only = testing::egoVolume();
  testing::fillVoxels(load_only, {11, -2.4, 1.0}, {13, 0.5, 1.5}, openocc::kTruck);
  SceneEstimate load_scene;
  load_scene.occupancy = load_only;
  const BevLayers load = makeRasterizer("occupancy")->rasterize(load_scene, BevGridSpec::stp3());
  const std::vector<float> load_layer(load.obstacle.begin(), load.obstacle.begin() + load.cells());

  const auto planner = makePlanner("sampling");
  const Plan by_boxes = planner->plan(inputFor(scene, "boxes", 5.0));
  const Plan by_occupancy = planner->plan(inputFor(scene, "occupancy", 5.0));
  EXPECT_GT(testing::footprintOverlap(load_layer, load.grid, by_boxes.trajectory), 0.f)
      << "boxes planner ends at x = " << by_boxes.trajectory.points.back().x;
  EXPECT_EQ(testing::footprintOverlap(load_layer, load.grid, by_occupancy.trajectory), 0.f)
      << "occupancy planner ends at x = " << by_occupancy.trajectory.points.back().x;
  // Both keep clear of the body itself.
  EXPECT_EQ(testing::footprintOverlap(testing::boxLayer(scene.boxes), load.grid, by_boxes.trajectory), 0.f);
}

TEST(SamplingPlanner, ConfigErrorsNameTheKey) {
  try {
    makePlanner("sampling", parseYamlText("normalization: {strategy: median}\n", "p.yaml"), "p.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("p.yaml:1: key 'normalization.strategy'"), std::string::npos) << e.what();
  }
  // A misspelled cost-term parameter is the user's error, named by file and line.
  OCCLOOP_EXPECT_THROW_WITH(
      makePlanner("sampling", parseYamlText("costs: [{name: safety, params: {radius: 1}}]\n", "q.yaml"), "q.yaml"),
      ConfigError, "q.yaml:1", "unknown parameter 'radius'", "margin_m");
  EXPECT_THROW(makePlanner("astar"), std::invalid_argument);
  // A normalization naming a term that is not configured is an error.
  OCCLOOP_EXPECT_THROW_WITH(makePlanner("sampling", parseYamlText("costs: [{name: progress}]\n", "r.yaml"), "r.yaml"),
                            ConfigError, "r.yaml:1", "normalization.terms names 'safety'");
}

TEST(SamplingPlanner, LatticeAndNormalizationsRunFromYaml) {
  SceneEstimate scene;
  scene.boxes = {testing::carBox(14, 0)};
  const PlanningInput in = inputFor(scene, "boxes", 8.0);
  for (const char* strategy : {"none", "max", "density", "rank"}) {
    const auto planner = makePlanner(
        "sampling",
        parseYamlText(std::string("sampler: {name: lattice}\nnormalization: {strategy: ") + strategy + "}\n", "s"), "s");
    const Plan plan = planner->plan(in);
    EXPECT_EQ(plan.candidates.size(), (8 + 1) * 5 * 11 * 3) << strategy;
    EXPECT_TRUE(plan.trajectory.allFinite()) << strategy;
  }
}

TEST(CeresRefiner, SmoothsTheCandidateAndStaysNearIt) {
  PlanningInput in;
  in.ego.speed = 5;
  in.bev = BevLayers::empty();
  CostContext ctx(in, EgoFootprint{});
  Trajectory zigzag;
  for (int k = 0; k < 6; ++k) {
    zigzag.points.push_back({(k + 1) * 0.5, 2.5 * (k + 1), (k % 2 ? 0.4 : -0.4), 0.0, 5.0});
  }
  RefinerSpec spec;
  spec.name = "ceres";
  const Trajectory out = makeRefiner(spec)->refine(ctx, zigzag, 5.f);
  ASSERT_EQ(out.size(), 6u);
  double in_rough = 0, out_rough = 0, moved = 0;
  for (int k = 1; k + 1 < 6; ++k) {
    in_rough += std::abs(zigzag.points[k + 1].y - 2 * zigzag.points[k].y + zigzag.points[k - 1].y);
    out_rough += std::abs(out.points[k + 1].y - 2 * out.points[k].y + out.points[k - 1].y);
  }
  for (int k = 0; k < 6; ++k) moved = std::max(moved, std::hypot(out.points[k].x - zigzag.points[k].x,
                                                                    out.points[k].y - zigzag.points[k].y));
  EXPECT_LT(out_rough, 0.5 * in_rough);
  EXPECT_LT(moved, 1.0);
  EXPECT_NEAR(out.points.back().x, 15.0, 1.0);
}

}  // namespace
}  // namespace occloop
