// The row / pipeline config: names checked against the registries when read, labels, and the
// planner file's own errors named by file and line.

#include "sim/pipeline/pipeline_config.hpp"

#include <gtest/gtest.h>

#include "core/config/yaml_config.hpp"
#include "planning/planners/planner_config.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

TEST(PipelineConfig, UnknownNamesAreLoadErrorsListingTheRegistry) {
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<RowConfig>("name: x\nsource: gt_boxess\n", "rows.yaml"), ConfigError,
                            "rows.yaml:2", "source", "unknown perception source 'gt_boxess'", "gt_boxes, gt_occupancy");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<RowConfig>("name: x\nrasterizer: occ\n", "rows.yaml"), ConfigError,
                            "rows.yaml:2", "unknown rasterizer 'occ'", "boxes", "occupancy", "segmentation");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<RowConfig>("name: x\nclasses: trucks\n", "rows.yaml"), ConfigError,
                            "rows.yaml:2", "'trucks' is not one of");
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<RowConfig>("source: gt_boxes\n", "rows.yaml"), ConfigError,
                            "missing required key 'name'");
}

class FixedSource : public PerceptionSource {
 public:
  std::string name() const override { return "test_fixed"; }
  SceneEstimate estimate(const Observation&) const override { return {}; }
};

TEST(PipelineConfig, ARegisteredPluginCanBeNamed) {
  EXPECT_THROW(loadYamlString<RowConfig>("name: x\nsource: test_fixed\n"), ConfigError);
  perceptionSourceRegistry().add("test_fixed", [](const SourceOptions&) { return std::make_unique<FixedSource>(); });
  const auto row = loadYamlString<RowConfig>("name: x\nsource: test_fixed\nrasterizer: boxes\n");
  EXPECT_EQ(row.pipeline.source, "test_fixed");
}

TEST(PipelineConfig, KeysStayFlatAndRoundTrip) {
  const auto row = loadYamlString<RowConfig>(
      "name: Bbox GT\nsource: pred_boxes\nsource_options: {path: d.json, score_threshold: 0.5}\n"
      "noise: {drop: 0.2}\ntarget: gt_endpoint\nrasterizer: boxes\nclasses: vehicle\nplanner: p.yaml\n");
  EXPECT_EQ(row.pipeline.source_options.path, "d.json");
  EXPECT_TRUE(row.pipeline.targetsExpertEndpoint());
  EXPECT_EQ(rowLabel(row), "Bbox GT - noisy GT (drop 20%) - target: GT end point");
  const auto again = loadYamlString<RowConfig>(emitYaml(toYaml(row)));
  EXPECT_EQ(emitYaml(toYaml(again)), emitYaml(toYaml(row)));
  EXPECT_EQ(again.pipeline.classes, "vehicle");
}

TEST(PipelineConfig, DuplicateLabelsAreErrors) {
  RowConfig a;
  a.name = "Bbox GT";
  RowConfig b = a;
  EXPECT_EQ(rowLabels({a}, "exp.yaml").size(), 1u);
  OCCLOOP_EXPECT_THROW_WITH(rowLabels({a, b}, "exp.yaml"), ConfigError, "exp.yaml", "two rows are labelled 'Bbox GT'");
  b.pipeline.noise.erode = 1;  // a noisy copy has a label of its own
  EXPECT_EQ(rowLabels({a, b}, "exp.yaml")[1], "Bbox GT - noisy GT (erode 1)");
}

TEST(PlannerConfigErrors, MisspelledCostTermParameterNamesFileAndLine) {
  testing::TempDir dir;
  testing::writeText(dir / "p.yaml",
                     "planner: sampling\nparams:\n  costs:\n    - {name: safety, weight: 1.0}\n"
                     "    - {name: headway, params: {distance: 10.0}}\n");
  const PlannerConfig cfg = loadPlannerConfig(dir / "p.yaml");
  OCCLOOP_EXPECT_THROW_WITH(makePlanner(cfg), ConfigError, "p.yaml:5", "costs[1]", "unknown parameter 'distance'",
                            "distance_m");
  testing::writeText(dir / "q.yaml", "planner: sampling\nparams:\n  costs:\n    - {name: saftey}\n");
  OCCLOOP_EXPECT_THROW_WITH(makePlanner(loadPlannerConfig(dir / "q.yaml")), ConfigError, "q.yaml:4",
                            "unknown cost term 'saftey'", "safety");
  testing::writeText(dir / "r.yaml", "planner: sampling\nparams:\n  normalization: {strategy: maximum}\n");
  OCCLOOP_EXPECT_THROW_WITH(makePlanner(loadPlannerConfig(dir / "r.yaml")), ConfigError, "r.yaml:3",
                            "unknown normalization 'maximum'", "density");
  testing::writeText(dir / "s.yaml", "planner: sampling\nparams:\n  refiner: {name: smooth}\n");
  OCCLOOP_EXPECT_THROW_WITH(makePlanner(loadPlannerConfig(dir / "s.yaml")), ConfigError, "s.yaml:3",
                            "unknown refiner 'smooth'", "ceres");
}

}  // namespace
}  // namespace occloop
