// Every planner config shipped in configs/planners loads and plans.

#include "planning/planners/planner_config.hpp"

#include <gtest/gtest.h>

#include "core/config/yaml_config.hpp"
#include "tests/planning/planning_scenes.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

TEST(PlannerConfigs, EveryShippedConfigLoadsAndPlans) {
  const auto dir = testing::projectRoot() / "configs" / "planners";
  ASSERT_TRUE(std::filesystem::exists(dir)) << dir;
  SceneEstimate scene;
  scene.boxes = {testing::carBox(14, 0)};
  PlanningInput in;
  in.ego.speed = 6;
  in.bev = makeRasterizer("boxes")->rasterize(scene, BevGridSpec::stp3());
  for (double x = -5.0; x <= 60.0; x += 2.0) in.route_centreline.push_back({x, 0.0});  // for planners that follow it
  for (int k = 1; k <= 6; ++k) in.expert_future.emplace_back(0.5 * k, 3.0 * k, 0.0);     // and the logged future
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    const PlannerConfig config = loadPlannerConfig(e.path());
    // The GRU refiner lives in its own library and needs a trained checkpoint (tests/planning/gru_*).
    if (config.params["refiner"] && config.params["refiner"]["name"].as<std::string>() == "gru") continue;
    const auto planner = makePlanner(config);
    const Plan plan = planner->plan(in);
    EXPECT_EQ(plan.trajectory.size(), 6u) << e.path();
    EXPECT_TRUE(plan.trajectory.allFinite()) << e.path();
    ++n;
  }
  EXPECT_GE(n, 7);
}

TEST(PlannerConfigs, ErrorsNameFileLineAndKey) {
  testing::TempDir dir;
  testing::writeText(dir / "bad.yaml", "planner: sampling\nparms: {}\n");
  OCCLOOP_EXPECT_THROW_WITH(loadPlannerConfig(dir / "bad.yaml"), ConfigError, "bad.yaml:2:", "unknown key 'parms'");
  testing::writeText(dir / "name.yaml", "planner: rrt\n");
  OCCLOOP_EXPECT_THROW_WITH(loadPlannerConfig(dir / "name.yaml"), ConfigError, "name.yaml:1:", "unknown planner 'rrt'",
                            "sampling");
  testing::writeText(dir / "deep.yaml", "planner: sampling\nparams:\n  sampler:\n    stp3: {num_sample: 10}\n");
  OCCLOOP_EXPECT_THROW_WITH(makePlanner(loadPlannerConfig(dir / "deep.yaml")), ConfigError, "deep.yaml:4:",
                            "unknown key 'sampler.stp3.num_sample'");
}

// A variant file: the base's params with the `set` keys changed, and errors naming the variant.
TEST(PlannerConfigs, BaseFileWithOverrides) {
  testing::TempDir dir;
  testing::writeText(dir / "base.yaml", "planner: sampling\nparams:\n  costs:\n    - {name: safety, weight: 1.0}\n"
                                        "  refiner: {name: none}\n");
  testing::writeText(dir / "variant.yaml", "base: base.yaml\nset: {costs.safety.weight: 2.5, refiner.name: ceres}\n");
  const PlannerConfig c = loadPlannerConfig(dir / "variant.yaml");
  EXPECT_EQ(c.planner, "sampling");
  EXPECT_DOUBLE_EQ(c.params["costs"][0]["weight"].as<double>(), 2.5);
  EXPECT_EQ(c.params["refiner"]["name"].as<std::string>(), "ceres");
  EXPECT_DOUBLE_EQ(loadPlannerConfig(dir / "base.yaml").params["costs"][0]["weight"].as<double>(), 1.0);  // untouched
  testing::writeText(dir / "chain.yaml", "base: variant.yaml\nset: {costs.safety.weight: 3}\n");
  EXPECT_DOUBLE_EQ(loadPlannerConfig(dir / "chain.yaml").params["costs"][0]["weight"].as<double>(), 3.0);
  testing::writeText(dir / "extra.yaml", "base: base.yaml\nparams: {}\n");
  OCCLOOP_EXPECT_THROW_WITH(loadPlannerConfig(dir / "extra.yaml"), ConfigError, "extra.yaml:2:", "unknown key 'params'");
  testing::writeText(dir / "term.yaml", "base: base.yaml\nset: {costs.comfort.weight: 1}\n");
  OCCLOOP_EXPECT_THROW_WITH(loadPlannerConfig(dir / "term.yaml"), ConfigError, "term.yaml", "no cost term 'comfort'");
  testing::writeText(dir / "loop.yaml", "base: loop.yaml\n");
  OCCLOOP_EXPECT_THROW_WITH(loadPlannerConfig(dir / "loop.yaml"), ConfigError, "nest too deep");
  testing::writeText(dir / "gone.yaml", "base: nothing.yaml\n");
  OCCLOOP_EXPECT_THROW_WITH(loadPlannerConfig(dir / "gone.yaml"), ConfigError, "nothing.yaml");
}

}  // namespace
}  // namespace occloop
