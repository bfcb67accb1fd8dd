// Paired differences between closed-loop rows and the open-vs-closed rank agreement.

#include "sim/closedloop/closed_loop_comparison.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/config/yaml_config.hpp"

namespace occloop {
namespace {

nlohmann::json line(const std::string& row, const std::string& scenario, double score) {
  return {{"row", row}, {"scenario", scenario}, {"episode", scenario + "#1"}, {"score", score}};
}

TEST(ClosedLoopComparison, PairedDifferencesUseTheScenariosBothRowsRan) {
  const std::vector<nlohmann::json> lines = {line("a", "s1", 0.5), line("a", "s2", 0.9), line("b", "s1", 0.7),
                                             line("b", "s2", 0.6), line("c", "s1", 0.1), line("b", "s3", 1.0)};
  const std::set<std::string> wanted = {"s1#1", "s2#1", "s3#1"};
  const auto d = pairedDifferences(lines, reportedPairs({}, {"a", "b", "c"}), wanted, 200, 1);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].row, "b");
  EXPECT_EQ(d[0].scenarios, 2);  // s3 has no "a" episode
  EXPECT_NEAR(d[0].score.mean, (0.2 - 0.3) / 2, 1e-12);
  EXPECT_LE(d[0].score.ci[0], d[0].score.mean);
  EXPECT_GE(d[0].score.ci[1], d[0].score.mean);
  EXPECT_EQ(d[1].scenarios, 1);
  EXPECT_NEAR(d[1].score.mean, -0.4, 1e-12);
}

// Configured pairs: each row against its own reference (the same planner's boxes), the seeds of a
// scenario averaged before the difference; pairs whose rows did not both run are left out.
TEST(ClosedLoopComparison, ConfiguredPairsCompareEachRowWithItsOwnReference) {
  const auto seeded = [](const std::string& row, const std::string& scenario, int seed, double score) {
    return nlohmann::json{{"row", row}, {"scenario", scenario}, {"episode", scenario + "@" + std::to_string(seed)}, {"score", score}};
  };
  const std::vector<nlohmann::json> lines = {seeded("box A", "s1", 1, 0.2), seeded("box A", "s1", 2, 0.4),
                                             seeded("occ A", "s1", 1, 0.9), seeded("occ A", "s1", 2, 0.5),
                                             seeded("box B", "s1", 1, 0.8), seeded("occ B", "s1", 1, 0.6)};
  const std::set<std::string> wanted = {"s1@1", "s1@2"};
  const std::vector<RowPair> configured = {{"occ A", "box A"}, {"occ B", "box B"}, {"occ B", "missing"}};
  const auto pairs = reportedPairs(configured, {"box A", "occ A", "box B", "occ B"});
  ASSERT_EQ(pairs.size(), 2u);
  // Without configured pairs: every row against the first, but none among a run's rows.
  EXPECT_EQ(reportedPairs({}, {"box A", "occ A", "box B"}).size(), 2u);
  EXPECT_TRUE(pairsAmong({}, {"box A", "occ A"}).empty());
  const auto d = pairedDifferences(lines, pairs, wanted, 200, 1);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].versus, "box A");
  EXPECT_NEAR(d[0].score.mean, 0.7 - 0.3, 1e-12);  // (0.9 + 0.5) / 2 - (0.2 + 0.4) / 2
  EXPECT_EQ(d[1].versus, "box B");
  EXPECT_NEAR(d[1].score.mean, -0.2, 1e-12);
  const std::string md = pairedMarkdown(d);
  EXPECT_NE(md.find("| occ B | box B | 1 | -0.200"), std::string::npos) << md;
  // A label that is no row's, and a row against itself, are the config's errors.
  EXPECT_THROW(checkPairs({{"occ A", "nope"}}, {"box A", "occ A"}, "x.yaml"), ConfigError);
  EXPECT_THROW(checkPairs({{"occ A", "occ A"}}, {"box A", "occ A"}, "x.yaml"), ConfigError);
  try {
    checkPairs({{"occ A", "nope"}}, {"box A", "occ A"}, "x.yaml");
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("x.yaml: key 'paired': 'nope'"), std::string::npos) << e.what();
  }
}

TEST(ClosedLoopComparison, RankCorrelationsWithTies) {
  EXPECT_NEAR(spearmanRho({1, 2, 3, 4}, {10, 20, 30, 40}), 1.0, 1e-12);
  EXPECT_NEAR(spearmanRho({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0, 1e-12);
  EXPECT_NEAR(kendallTauB({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0, 1e-12);
  // Ties: tau-b = (C - D) / sqrt((n0 + ties_a) (n0 + ties_b)); here C 5, D 0, one tie in b.
  EXPECT_NEAR(kendallTauB({1, 2, 3, 4}, {1, 1, 2, 3}), 5.0 / std::sqrt(6.0 * 5.0), 1e-12);
  EXPECT_NEAR(spearmanRho({1, 2, 3}, {1, 3, 2}), 0.5, 1e-12);
  EXPECT_TRUE(std::isnan(spearmanRho({1}, {2})));
  EXPECT_TRUE(std::isnan(kendallTauB({1, 1}, {2, 2})));
}

TEST(ClosedLoopComparison, OpenLoopRowsAreMatchedByNameAndLowerIsBetter) {
  const nlohmann::json open = nlohmann::json::array(
      {{{"row", "boxes"}, {"l2_m", {1.0, 2.0, 3.0}}, {"collision_stp3", {0.3, 0.3, 0.3}}},
       {{"row", "occupancy"}, {"l2_m", {2.0, 3.0, 4.0}}, {"collision_stp3", {0.1, 0.1, 0.1}}},
       {{"row", "seg"}, {"l2_m", {3.0, 4.0, 5.0}}, {"collision_stp3", {0.2, 0.2, 0.2}}},
       {{"row", "open only"}, {"l2_m", 0.1}}});
  const auto r = openClosedAgreement(open, {{"boxes", 0.3}, {"occupancy", 0.9}, {"seg", 0.5}, {"closed only", 1.0}});
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].open_metric, "l2_m");
  EXPECT_EQ(r[0].rows.size(), 3u);
  EXPECT_NEAR(r[0].spearman, -0.5, 1e-12);  // the best L2 (boxes) drives worst
  EXPECT_EQ(r[1].open_metric, "collision_stp3");
  EXPECT_NEAR(r[1].spearman, 1.0, 1e-12);   // fewer open-loop collisions, higher score
  EXPECT_TRUE(r[2].rows.empty());
  EXPECT_NE(comparisonMarkdown({}, r).find("Spearman"), std::string::npos);
}

// The three measurements of a row side by side: the open loop's at its last horizon, this run's
// score with its interval, the other run's; a row a summary lacks (or has without samples) is "-".
TEST(ClosedLoopComparison, TheLoopsAreJoinedByRowName) {
  const nlohmann::json open = nlohmann::json::array(
      {{{"row", "boxes"}, {"samples", 40}, {"l2_m", {1.0, 2.0, 3.5}}, {"collision_stp3", {0.0, 0.01, 0.02}},
        {"collision_occupancy", {0.0, 0.0, 0.05}}},
       {{"row", "occupancy"}, {"samples", 0}, {"l2_m", {1.0, 2.0, 3.0}}}});
  const nlohmann::json other = nlohmann::json::array(
      {{{"row", "boxes"}, {"episodes", 10}, {"score", 0.25}}, {{"row", "occupancy"}, {"episodes", 0}}});
  IntervalEstimate s;
  s.mean = 0.8;
  s.ci = {0.7, 0.9};
  const auto rows = joinMeasurements({{"boxes", s}, {"occupancy", std::nullopt}, {"log future", s}}, open, other);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_DOUBLE_EQ(*rows[0].l2_m, 3.5);
  EXPECT_DOUBLE_EQ(*rows[0].collision_occupancy, 0.05);
  EXPECT_DOUBLE_EQ(*rows[0].other_score, 0.25);
  EXPECT_FALSE(rows[1].l2_m);  // its open-loop row has no samples
  EXPECT_FALSE(rows[1].other_score);
  EXPECT_FALSE(rows[1].score);
  EXPECT_FALSE(rows[2].l2_m);  // in neither summary
  const std::string md = joinedMarkdown(rows, "PDMS", "closed-loop score", true, true);
  EXPECT_NE(md.find("| boxes | 3.50 | 2.00 | 5.00 | 0.800 [0.700, 0.900] | 0.250 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| occupancy | - | - | - | - | - |"), std::string::npos) << md;
  EXPECT_EQ(joinedJson(rows)[0]["other_score"], 0.25);

  // This run's score over the samples the open loop scored for the row: key frames k1, k2 of the
  // three here (k3 the open loop left out; a line of another run's episode is not counted).
  auto with_samples = rows;
  const std::vector<nlohmann::json> lines = {
      {{"row", "boxes"}, {"episode", "s#1"}, {"sample", "k1"}, {"score", 0.6}},
      {{"row", "boxes"}, {"episode", "s#2"}, {"sample", "k2"}, {"score", 0.8}},
      {{"row", "boxes"}, {"episode", "s#3"}, {"sample", "k3"}, {"score", 0.0}},
      {{"row", "boxes"}, {"episode", "old#1"}, {"sample", "k1"}, {"score", 0.0}}};
  const std::vector<nlohmann::json> open_lines = {{{"row", "boxes"}, {"sample", "k1"}},
                                                  {{"row", "boxes"}, {"sample", "k2"}},
                                                  {{"row", "occupancy"}, {"sample", "k3"}}};
  addScoresOnOpenSamples(with_samples, lines, {"s#1", "s#2", "s#3"}, open_lines);
  ASSERT_TRUE(with_samples[0].score_on_open_samples);
  EXPECT_DOUBLE_EQ(*with_samples[0].score_on_open_samples, 0.7);
  EXPECT_EQ(with_samples[0].open_samples_scored, 2);
  EXPECT_FALSE(with_samples[1].score_on_open_samples);  // no line of this run for its sample
  EXPECT_NE(joinedMarkdown(with_samples, "PDMS", "other", true, false).find("| 0.800 [0.700, 0.900] | 0.700 (2) |"),
            std::string::npos);
}

}  // namespace
}  // namespace occloop
