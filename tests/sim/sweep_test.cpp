#include "sim/sweep/sweep.hpp"

#include <gtest/gtest.h>

#include "apps/torch_module.hpp"
#include "core/config/yaml_config.hpp"
#include "core/formats/json_io.hpp"
#include "sim/closedloop/closed_loop_experiment.hpp"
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
  apps::registerTorchParts();  // compare.yaml lists the OccNet row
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

// A closed-loop experiment (told by its `scenarios`) gives closed-loop variants: the experiment
// copied with absolute scenario and scoring paths (so it runs from the variant's folder) and the
// variant's planners; `max_samples` is for open-loop experiments only.
TEST(Sweep, AClosedLoopExperimentGivesClosedLoopVariants) {
  testing::TempDir dir;
  const auto experiment = testing::projectRoot() / "configs/experiments/closedloop_default.yaml";
  EXPECT_TRUE(isClosedLoopExperiment(experiment));
  EXPECT_FALSE(isClosedLoopExperiment(testing::projectRoot() / "configs/experiments/compare.yaml"));
  SweepConfig cfg;
  cfg.experiment = experiment.string();
  cfg.rows = {"Occupancy GT (full)"};
  cfg.grid = {{"costs.safety.params.margin_m", {"0.5", "2.0"}}};
  const auto variants = prepareSweep(cfg, testing::projectRoot(), dir.path());
  ASSERT_EQ(variants.size(), 2u);
  for (const auto& v : variants) {
    EXPECT_TRUE(v.closed_loop);
    const auto exp = loadYamlFile<ClosedLoopExperimentConfig>(v.experiment_file);
    ASSERT_EQ(exp.rows.size(), 1u);
    ASSERT_EQ(exp.scenarios.size(), 4u);
    for (const auto& s : exp.scenarios) EXPECT_TRUE(std::filesystem::path(s).is_absolute() && std::filesystem::exists(s)) << s;
    EXPECT_TRUE(std::filesystem::exists(exp.scoring)) << exp.scoring;
  }
  const auto exp = loadYamlFile<ClosedLoopExperimentConfig>(variants[1].experiment_file);
  const YAML::Node p = parseYamlFile(exp.rows[0].pipeline.planner);
  EXPECT_DOUBLE_EQ(p["params"]["costs"][0]["params"]["margin_m"].as<double>(), 2.0);
  cfg.max_samples = 10;
  OCCLOOP_EXPECT_THROW_WITH(prepareSweep(cfg, testing::projectRoot(), dir / "bad"), ConfigError, "max_samples");
}

// The closed-loop table and its JSON from the variants' summaries, a variant that did not finish
// named as missing.
TEST(Sweep, SummarizesClosedLoopVariantsByScoreAndAtFaultEpisodes) {
  testing::TempDir dir;
  std::vector<SweepVariant> variants(2);
  for (int i = 0; i < 2; ++i) {
    variants[i].name = i == 0 ? "margin 0.5" : "margin 2";
    variants[i].dir = dir / ("v" + std::to_string(i));
    variants[i].closed_loop = true;
    std::filesystem::create_directories(variants[i].dir);
  }
  testing::writeText(variants[0].dir / "summary.json",
                     R"([{"row": "Bbox GT", "episodes": 4, "score": 0.61, "score_ci": [0.4, 0.8], "progress_ratio": 0.9,
                          "progress_ratio_ci": [0.8, 1.0], "route_completion": 0.7, "at_fault_episodes": 1,
                          "failed": ["protruding_load"]}])");
  const std::string md = summarizeSweep(variants, dir.path());
  EXPECT_NE(md.find("| margin 0.5 | Bbox GT | 4 | 0.610 [0.400, 0.800] | 0.900 [0.800, 1.000] | 0.700 | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("margin 2 | missing"), std::string::npos) << md;
  const auto js = readJsonFile(dir / "sweep.json");
  ASSERT_EQ(js.size(), 1u);
  EXPECT_EQ(js[0]["failed"][0], "protruding_load");
  EXPECT_TRUE(std::filesystem::exists(dir / "sweep.png"));
}

}  // namespace
}  // namespace occloop
