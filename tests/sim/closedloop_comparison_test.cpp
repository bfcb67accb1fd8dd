// Paired differences between closed-loop rows and the open-vs-closed rank agreement.

#include "sim/closedloop/closed_loop_comparison.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace occloop {
namespace {

nlohmann::json line(const std::string& row, const std::string& scenario, double score) {
  return {{"row", row}, {"scenario", scenario}, {"episode", scenario + "#1"}, {"score", score}};
}

TEST(ClosedLoopComparison, PairedDifferencesUseTheScenariosBothRowsRan) {
  const std::vector<nlohmann::json> lines = {line("a", "s1", 0.5), line("a", "s2", 0.9), line("b", "s1", 0.7),
                                             line("b", "s2", 0.6), line("c", "s1", 0.1), line("b", "s3", 1.0)};
  const std::set<std::string> wanted = {"s1#1", "s2#1", "s3#1"};
  const auto d = pairedDifferences(lines, {"a", "b", "c"}, "a", wanted, 200, 1);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].row, "b");
  EXPECT_EQ(d[0].scenarios, 2);  // s3 has no "a" episode
  EXPECT_NEAR(d[0].score.mean, (0.2 - 0.3) / 2, 1e-12);
  EXPECT_LE(d[0].score.ci[0], d[0].score.mean);
  EXPECT_GE(d[0].score.ci[1], d[0].score.mean);
  EXPECT_EQ(d[1].scenarios, 1);
  EXPECT_NEAR(d[1].score.mean, -0.4, 1e-12);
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

}  // namespace
}  // namespace occloop
