// OccNet's heads: the MLP's shapes, and the focal and flow losses against their formulas worked
// out by hand.

#include "perception/occnet/heads.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace occloop {
namespace {

double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

// One focal term: -alpha_t (1 - p_t)^gamma log(p_t).
double focal(double logit, bool positive, double gamma = 2.0, double alpha = 0.25) {
  const double p = sigmoid(logit);
  const double p_t = positive ? p : 1 - p;
  const double a = positive ? alpha : 1 - alpha;
  return -a * std::pow(1 - p_t, gamma) * std::log(p_t);
}

TEST(OccNetHeads, VoxelMlpKeepsTheGrid) {
  VoxelMlp head(VoxelMlpOptions{8, 16, 5});
  EXPECT_EQ(head->forward(torch::randn({2, 8, 3, 4, 6})).sizes(), (std::vector<int64_t>{2, 5, 3, 4, 6}));
}

// Three voxels, two classes: class 0, class 1 and free (label 2, negative in both channels); the
// sum of six focal terms over the two non-free voxels.
TEST(OccNetHeads, FocalLossIsItsFormulaOverNonFreeVoxels) {
  const auto logits = torch::tensor({{0.5, -1.0, 2.0}, {-0.3, 1.5, -2.0}}, torch::kFloat64).view({1, 2, 3});
  const auto labels = torch::tensor({0, 1, 2}, torch::kInt64).view({1, 3});
  const double expected = (focal(0.5, true) + focal(-0.3, false) + focal(-1.0, false) + focal(1.5, true) +
                           focal(2.0, false) + focal(-2.0, false)) /
                          2.0;
  EXPECT_NEAR(sigmoidFocalLoss(logits, labels, {}).item<double>(), expected, 1e-12);
  // An all-reduced divisor replaces the local count.
  EXPECT_NEAR(sigmoidFocalLoss(logits, labels, {}, 8.0).item<double>(), expected * 2.0 / 8.0, 1e-12);
}

// Label weights multiply each voxel's terms by its label's weight: class 0's voxel x 3, class 1's
// x 0.5, the free voxel x 2; the divisor stays the count of non-free voxels. A weight list of the
// wrong length is refused.
TEST(OccNetHeads, LabelWeightsScaleEachVoxelsTerms) {
  const auto logits = torch::tensor({{0.5, -1.0, 2.0}, {-0.3, 1.5, -2.0}}, torch::kFloat64).view({1, 2, 3});
  const auto labels = torch::tensor({0, 1, 2}, torch::kInt64).view({1, 3});
  FocalLossOptions o;
  o.label_weights = torch::tensor({3.0, 0.5, 2.0});
  const double expected = (3.0 * (focal(0.5, true) + focal(-0.3, false)) + 0.5 * (focal(-1.0, false) + focal(1.5, true)) +
                           2.0 * (focal(2.0, false) + focal(-2.0, false))) /
                          2.0;
  EXPECT_NEAR(sigmoidFocalLoss(logits, labels, o).item<double>(), expected, 1e-6);
  o.label_weights = torch::tensor({1.0, 1.0});
  EXPECT_THROW(sigmoidFocalLoss(logits, labels, o), std::invalid_argument);
}

TEST(OccNetHeads, FlowLossCountsForegroundVoxelsOnly) {
  const auto flow = torch::tensor({1.0, 2.0, 3.0, -1.0, 0.0, 5.0}).view({1, 2, 3});
  const auto target = torch::zeros({1, 2, 3});
  const auto fg = torch::tensor({true, false, true}).view({1, 3});
  // |1| + |-1| (voxel 0) + |3| + |5| (voxel 2), over 2 voxels.
  EXPECT_FLOAT_EQ(foregroundFlowL1(flow, target, fg).item<float>(), (1 + 1 + 3 + 5) / 2.0f);
}

}  // namespace
}  // namespace occloop
