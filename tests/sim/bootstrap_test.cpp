// Bootstrap intervals over groups: exact means, seeded resamples, degenerate cases.

#include "sim/pipeline/bootstrap.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace occloop {
namespace {

TEST(Bootstrap, MeanOfAllValuesAndAnIntervalAroundIt) {
  const std::map<std::string, std::vector<double>> by_scene = {
      {"a", {0.0, 0.0, 1.0}}, {"b", {1.0}}, {"c", {0.0, 0.0}}, {"d", {1.0, 1.0, 1.0, 1.0}}};
  const IntervalEstimate e = bootstrapMean(by_scene, 500, 7);
  EXPECT_DOUBLE_EQ(e.mean, 6.0 / 10.0);
  EXPECT_LE(e.ci[0], e.mean);
  EXPECT_GE(e.ci[1], e.mean);
  EXPECT_LT(e.ci[0], e.ci[1]);
  EXPECT_GE(e.ci[0], 0.0);
  EXPECT_LE(e.ci[1], 1.0);
  // Seeded: the same draws give the same interval, another seed (almost surely) another one.
  const IntervalEstimate again = bootstrapMean(by_scene, 500, 7);
  EXPECT_EQ(again.ci, e.ci);
  const IntervalEstimate other = bootstrapMean(by_scene, 500, 8);
  EXPECT_DOUBLE_EQ(other.mean, e.mean);
}

TEST(Bootstrap, DegenerateInputs) {
  const IntervalEstimate none = bootstrapMean({}, 100, 0);
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_TRUE(std::isnan(none.ci[0]));
  const IntervalEstimate one = bootstrapMean({{"a", {1.0, 2.0}}}, 100, 0);
  EXPECT_DOUBLE_EQ(one.mean, 1.5);
  EXPECT_DOUBLE_EQ(one.ci[0], 1.5);
  EXPECT_DOUBLE_EQ(one.ci[1], 1.5);
  const IntervalEstimate no_draws = bootstrapMean({{"a", {1.0}}, {"b", {3.0}}}, 0, 0);
  EXPECT_DOUBLE_EQ(no_draws.ci[0], 2.0);
}

}  // namespace
}  // namespace occloop
