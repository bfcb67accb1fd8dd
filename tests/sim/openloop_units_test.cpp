// The open loop's units on hand-built inputs: summary aggregation and its JSON, the report's row
// choice and disagreements, box-invisible cells, sample cuts, and earlier resolved configs.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "apps/torch_module.hpp"
#include "core/config/yaml_config.hpp"
#include "sim/openloop/log_samples.hpp"
#include "sim/openloop/metric_ground_truth.hpp"
#include "sim/openloop/openloop_experiment.hpp"
#include "sim/openloop/openloop_report.hpp"
#include "sim/openloop/openloop_summary.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

nlohmann::json line(const std::string& row, const std::string& sample, const std::string& scene, std::vector<double> l2,
                    std::vector<int> col) {
  return {{"row", row}, {"sample", sample}, {"scene", scene}, {"l2", l2}, {"col_stp3", col}};
}

TEST(OpenLoopSummary, ConventionsFromPerStepValues) {
  std::vector<nlohmann::json> lines = {
      line("A", "s1", "x", {1, 1, 2, 2, 3, 3}, {0, 0, 0, 1, 0, 0}),
      line("A", "s2", "y", {0, 0, 0, 0, 0, 6}, {0, 0, 0, 0, 0, 1}),
      line("B", "s1", "x", {9, 9, 9, 9, 9, 9}, {1, 1, 1, 1, 1, 1}),
  };
  lines[0]["col_any"] = std::vector<int>{0, 0, 0, 1, 0, 0};
  lines[0]["col_uniad"] = std::vector<int>{0, 0, 0, 0, 0, 0};  // UniAD's own per-step flags
  lines[1]["col_uniad"] = std::vector<int>{0, 0, 0, 0, 0, 1};
  const SummaryOptions options{50, 3};
  const OpenLoopSummaryRow a = summarizeRow("A", lines, {"s1", "s2"}, "", options);
  EXPECT_EQ(a.samples, 2);
  EXPECT_DOUBLE_EQ(a.l2.at[0].mean, 0.5);               // stp3: mean of the steps up to 1 s
  EXPECT_DOUBLE_EQ(a.l2.at[2].mean, (2.0 + 1.0) / 2);   // ... and up to 3 s
  EXPECT_DOUBLE_EQ(a.l2_uniad.at[2].mean, (3.0 + 6.0) / 2);  // uniad: the value at step 2T
  EXPECT_DOUBLE_EQ(a.col.at[1].mean, (0.25 + 0.0) / 2);
  EXPECT_DOUBLE_EQ(a.col_uniad.at[2].mean, 0.5);
  EXPECT_DOUBLE_EQ(a.col_uniad.at[1].mean, 0.0);  // from col_uniad, not col_stp3 (set at step 4)
  EXPECT_DOUBLE_EQ(a.col_any.at[1].mean, 1.0);  // only the first line has it: any collision up to 2 s
  EXPECT_DOUBLE_EQ(a.col_any.at[0].mean, 0.0);
  EXPECT_TRUE(std::isnan(a.col_occ.at[0].mean));
  EXPECT_FALSE(a.has_occ_metric);
  // Only this run's samples count; a row without lines reports its reason.
  EXPECT_EQ(summarizeRow("A", lines, {"s2"}, "", options).samples, 1);
  const OpenLoopSummaryRow c = summarizeRow("C", lines, {"s1"}, "predictions file absent", options);
  EXPECT_EQ(c.samples, 0);
  EXPECT_EQ(c.missing, "predictions file absent");
  EXPECT_EQ(summarizeRow("C", lines, {"s1"}, "", options).missing, "no sample");
}

TEST(OpenLoopSummary, JsonKeepsItsKeysAndWritesNanAsNull) {
  const std::vector<nlohmann::json> lines = {line("A", "s1", "x", {1, 1, 1, 1, 1, 1}, {0, 0, 0, 0, 0, 0})};
  const auto rows = std::vector<OpenLoopSummaryRow>{summarizeRow("A", lines, {"s1"}, "", {10, 0})};
  const nlohmann::ordered_json js = summaryJson(rows);
  std::vector<std::string> keys;
  for (const auto& [k, v] : js[0].items()) keys.push_back(k);
  const std::vector<std::string> expected = {
      "row", "samples", "l2_m", "l2_ci", "collision_stp3", "collision_stp3_ci", "collision_occupancy",
      "collision_occupancy_ci", "l2_uniad_m", "collision_uniad", "collision_any", "collision_stp3_exact", "collision_stp3_point", "collision_box_invisible",
      "collision_box_invisible_ci", "collision_occupancy_any", "collision_occupancy_any_ci", "exposed_fraction",
      "missing"};
  EXPECT_EQ(keys, expected);
  EXPECT_EQ(js[0]["collision_occupancy"].dump(), "[null,null,null]");  // no value: written as null
  EXPECT_DOUBLE_EQ(js[0]["l2_m"][2].get<double>(), 1.0);
  EXPECT_NE(summaryMarkdown(rows).find("| A | 1 | 1.00 [1.00, 1.00] "), std::string::npos) << summaryMarkdown(rows);
}

TEST(OpenLoopReport, ComparedRowsAndDisagreements) {
  const std::vector<std::string> labels = {"A", "B", "C"};
  EXPECT_EQ(comparedRows({}, labels), (std::array<std::size_t, 2>{0, 1}));
  OpenLoopReportConfig cfg;
  cfg.compare = {"C", "A"};
  EXPECT_EQ(comparedRows(cfg, labels), (std::array<std::size_t, 2>{2, 0}));
  EXPECT_EQ(comparedRows({}, {"A"}), (std::array<std::size_t, 2>{0, 0}));
  cfg.compare = {"A"};
  OCCLOOP_EXPECT_THROW_WITH(comparedRows(cfg, labels), ConfigError, "two rows, not 1");
  cfg.compare = {"A", "Z"};
  OCCLOOP_EXPECT_THROW_WITH(comparedRows(cfg, labels), ConfigError, "no row 'Z'");

  std::vector<nlohmann::json> lines;
  const auto occ = [&](const std::string& row, const std::string& sample, std::vector<int> col_occ) {
    nlohmann::json j = line(row, sample, "x", {0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0});
    j["col_occ"] = col_occ;
    lines.push_back(j);
  };
  occ("A", "s1", {0, 0, 0, 0, 0, 1});
  occ("B", "s1", {0, 0, 0, 0, 0, 0});
  occ("A", "s2", {0, 0, 0, 0, 0, 0});
  occ("B", "s2", {0, 0, 0, 0, 0, 0});
  occ("A", "s3", {1, 0, 0, 0, 0, 0});  // B has no line for s3: unknown, not a disagreement
  const auto d = disagreements(lines, {"s1", "s2", "s3"}, {"A", "B"});
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].sample, "s1");
  EXPECT_EQ(d[0].collides, (std::array<bool, 2>{true, false}));
  EXPECT_TRUE(disagreements(lines, {"s2", "s3"}, {"A", "B"}).empty());
}

TEST(MetricGroundTruth, BoxInvisibleCellsAreThoseFarFromEveryBoxCell) {
  BevGridSpec g = BevGridSpec::stp3();
  std::vector<float> occ(g.numCells(), 0.f), boxes(g.numCells(), 0.f);
  occ[g.flatIndex(10, 10)] = 1.f;  // next to a box cell: part of the boxed object
  boxes[g.flatIndex(11, 11)] = 1.f;
  occ[g.flatIndex(50, 50)] = 1.f;  // far from every box: a load, a cone, background
  occ[g.flatIndex(0, 0)] = 1.f;    // the border is handled
  const std::vector<float> inv = boxInvisibleCells(occ, boxes, g);
  EXPECT_EQ(inv[g.flatIndex(10, 10)], 0.f);
  EXPECT_EQ(inv[g.flatIndex(50, 50)], 1.f);
  EXPECT_EQ(inv[g.flatIndex(0, 0)], 1.f);
  float sum = 0;
  for (float v : inv) sum += v;
  EXPECT_EQ(sum, 2.f);
}

TEST(SampleCut, FirstOrSpread) {
  std::vector<nuscenes::Token> tokens;
  for (int i = 0; i < 10; ++i) tokens.push_back(nuscenes::Token::fromString(fmt::format("{:032x}", i)));
  EXPECT_EQ(cutTokens(tokens, 0, SampleCut::First).size(), 10u);
  EXPECT_EQ(cutTokens(tokens, 20, SampleCut::Spread).size(), 10u);
  const auto first = cutTokens(tokens, 3, SampleCut::First);
  ASSERT_EQ(first.size(), 3u);
  EXPECT_EQ(first[2], tokens[2]);
  const auto spread = cutTokens(tokens, 3, SampleCut::Spread);
  ASSERT_EQ(spread.size(), 3u);
  EXPECT_EQ(spread[1], tokens[3]);
  EXPECT_EQ(spread[2], tokens[6]);
}

// A config.resolved.yaml written before the pipeline refactor (rows with the same flat keys) loads.
TEST(OpenLoopConfig, EarlierResolvedConfigsStillLoad) {
  apps::registerTorchParts();  // the earlier comparison lists the OccNet row
  const auto cfg = loadYamlFile<OpenLoopConfig>(testing::projectRoot() / "tests/sim/data/compare_resolved_0.1.yaml");
  ASSERT_GE(cfg.rows.size(), 10u);
  EXPECT_EQ(cfg.rows[0].name, "Bbox GT");
  EXPECT_EQ(cfg.rows[2].pipeline.classes, "full");
  EXPECT_EQ(rowLabel(cfg.rows[4]), "Bbox GT - noisy GT (detector: drop 20%, 0.5 m, 1 FP)");
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

// The selection hold-out: by name alone, the same in any order, about the fraction asked for, at
// least one scene and never all.
TEST(SelectionScenes, HoldsOutAFractionOfScenesByNameHash) {
  std::vector<std::string> names;
  for (int i = 0; i < 40; ++i) names.push_back(fmt::format("scene-{:04d}", i));
  const std::set<std::string> a = selectionScenes(names, 0.1);
  EXPECT_EQ(a.size(), 4u);
  std::vector<std::string> reversed(names.rbegin(), names.rend());
  EXPECT_EQ(selectionScenes(reversed, 0.1), a);
  for (const auto& s : selectionScenes(names, 0.2)) EXPECT_TRUE(s.find("scene-") == 0);
  EXPECT_EQ(selectionScenes({"a", "b"}, 0.01).size(), 1u);
  EXPECT_EQ(selectionScenes({"a", "b"}, 0.99).size(), 1u);
  EXPECT_THROW(selectionScenes({"a"}, 0.1), std::invalid_argument);
  EXPECT_THROW(selectionScenes(names, 0.0), std::invalid_argument);
  EXPECT_THROW(selectionScenes(names, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

// Paired differences: B - A on the samples both rows have, resampled by scene together.
TEST(OpenLoopSummary, PairedDifferencesOnSharedSamples) {
  const auto ln = [](const std::string& row, const std::string& sample, const std::string& scene, double l2, int col) {
    nlohmann::json j = {{"row", row}, {"sample", sample}, {"scene", scene}};
    j["l2"] = std::vector<double>(6, l2);
    j["col_stp3"] = std::vector<int>(6, col);
    return j;
  };
  const std::vector<nlohmann::json> lines = {ln("A", "s1", "x", 1.0, 0), ln("A", "s2", "y", 2.0, 1), ln("B", "s1", "x", 3.0, 1),
                                             ln("B", "s2", "y", 2.5, 1), ln("B", "s3", "y", 9.0, 1),  // s3: not in A
                                             ln("C", "s3", "y", 1.0, 0)};
  const auto diffs = pairedDifferences("A", {"A", "B", "C"}, lines, {"s1", "s2", "s3"}, {200, 1});
  ASSERT_EQ(diffs.size(), 1u);  // C shares no sample with A
  EXPECT_EQ(diffs[0].row, "B");
  EXPECT_EQ(diffs[0].samples, 2);
  EXPECT_DOUBLE_EQ(diffs[0].l2.at[2].mean, ((3.0 - 1.0) + (2.5 - 2.0)) / 2);
  EXPECT_DOUBLE_EQ(diffs[0].col.at[0].mean, 0.5);
  EXPECT_LE(diffs[0].l2.at[2].ci[0], 0.5 + 1e-12);  // the scene-level differences are 2.0 and 0.5
  EXPECT_GE(diffs[0].l2.at[2].ci[1], 2.0 - 1e-12);
  EXPECT_TRUE(std::isnan(diffs[0].col_occ.at[0].mean));  // no occupancy metric on these lines
  const std::string md = pairedDifferencesMarkdown("A", diffs);
  EXPECT_NE(md.find("| B | 2 | +1.25 ["), std::string::npos) << md;
  EXPECT_EQ(pairedDifferencesJson("A", diffs)["rows"][0]["row"], "B");
}

}  // namespace
}  // namespace occloop
