#include "sim/openloop/sweep.hpp"

#include <gtest/gtest.h>

#include "core/config/yaml_config.hpp"
#include "perception/occnet/occnet_source.hpp"
#include "planning/planners/planner_config.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

TEST(Sweep, OverridesAddressCostTermsByNameAndNestedKeys) {
  YAML::Node planner = YAML::Load(R"(
params:
  costs:
    - {name: safety, weight: 1.0, params: {margin_m: 1.0}}
    - {name: progress, weight: 0.5}
  normalization: {strategy: none}
)");
  YAML::Node params = planner["params"];
  applyPlannerOverride(params, "costs.progress.weight", "0.25", "p.yaml");
  applyPlannerOverride(params, "costs.safety.params.margin_m", "2.0", "p.yaml");
  applyPlannerOverride(params, "normalization.strategy", "max", "p.yaml");
  applyPlannerOverride(params, "refiner.name", "ceres", "p.yaml");  // a new key
  EXPECT_DOUBLE_EQ(planner["params"]["costs"][1]["weight"].as<double>(), 0.25);
  EXPECT_DOUBLE_EQ(planner["params"]["costs"][0]["weight"].as<double>(), 1.0);  // the others untouched
  EXPECT_DOUBLE_EQ(planner["params"]["costs"][0]["params"]["margin_m"].as<double>(), 2.0);
  EXPECT_EQ(planner["params"]["normalization"]["strategy"].as<std::string>(), "max");
  EXPECT_EQ(planner["params"]["refiner"]["name"].as<std::string>(), "ceres");
  EXPECT_EQ(planner["params"]["costs"].size(), 2u);
  try {
    applyPlannerOverride(params, "costs.headway.weight", "1", "p.yaml");
    FAIL() << "no such cost term";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("headway"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("p.yaml"), std::string::npos);
  }
}

TEST(Sweep, ExpandsTheGridAndTheListIntoRunnableVariants) {
  registerOccNetSource();  // compare.yaml lists the OccNet row
  testing::TempDir dir;
  SweepConfig cfg;
  cfg.experiment = (testing::projectRoot() / "configs/experiments/compare.yaml").string();
  cfg.rows = {"Bbox GT", "Occupancy GT (full)"};
  cfg.grid = {{"normalization.strategy", {"none", "max"}}, {"costs.safety.weight", {"0.5", "2"}}};
  cfg.list = {{"ceres", {{"refiner.name", "ceres"}}}};
  const auto variants = prepareSweep(cfg, testing::projectRoot(), dir.path());
  ASSERT_EQ(variants.size(), 5u);
  EXPECT_EQ(variants[4].name, "ceres");
  for (const auto& v : variants) {
    const auto exp = loadYamlFile<OpenLoopConfig>(v.experiment_file);
    ASSERT_EQ(exp.rows.size(), 2u);
    EXPECT_EQ(exp.rows[1].pipeline.classes, "full");
    EXPECT_TRUE(std::filesystem::exists(exp.rows[0].pipeline.planner));
  }
  const YAML::Node p = parseYamlFile(loadYamlFile<OpenLoopConfig>(variants[3].experiment_file).rows[0].pipeline.planner);
  EXPECT_EQ(p["params"]["normalization"]["strategy"].as<std::string>(), "max");
  EXPECT_DOUBLE_EQ(p["params"]["costs"][0]["weight"].as<double>(), 2.0);
  // A key that breaks the planner's schema fails before anything runs, naming the file.
  cfg.list = {{"bad", {{"normalization.strategy", "sideways"}}}};
  cfg.grid.clear();
  EXPECT_THROW(prepareSweep(cfg, testing::projectRoot(), dir / "bad"), ConfigError);
  cfg.rows = {"No such row"};
  EXPECT_THROW(prepareSweep(cfg, testing::projectRoot(), dir / "bad2"), ConfigError);
}

}  // namespace
}  // namespace occloop
