#include "core/math/linear_assignment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

namespace occloop {
namespace {

// The least cost over every injective map of the smaller side into the larger, by enumeration.
double bruteForceCost(const Eigen::MatrixXd& c) {
  const bool t = c.rows() > c.cols();
  const Eigen::MatrixXd a = t ? Eigen::MatrixXd(c.transpose()) : c;
  std::vector<int> cols(static_cast<std::size_t>(a.cols()));
  std::iota(cols.begin(), cols.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {  // every permutation's first a.rows() columns (repeats are harmless)
    double sum = 0.0;
    for (int r = 0; r < a.rows(); ++r) sum += a(r, cols[static_cast<std::size_t>(r)]);
    best = std::min(best, sum);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

TEST(LinearAssignment, ASquareCaseWorkedByHand) {
  // Row 0 takes column 1 (1), row 1 column 0 (2), row 2 column 2 (2): total 5, the least of the six
  // permutations; greedily taking the smallest entry first (row 2, column 1 at 0.5) ends at 5.5.
  Eigen::MatrixXd c(3, 3);
  c << 4, 1, 3,
       2, 0.6, 5,
       3, 0.5, 2;
  const Assignment a = solveLinearAssignment(c);
  EXPECT_EQ(a.rows, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(a.cols, (std::vector<int>{1, 0, 2}));
  EXPECT_DOUBLE_EQ(a.cost, 5.0);
}

TEST(LinearAssignment, RectangularMatricesAssignTheSmallerSide) {
  Eigen::MatrixXd wide(2, 4);  // two ground-truth rows, four candidate columns
  wide << 9, 1, 9, 9,
          9, 2, 3, 9;
  const Assignment w = solveLinearAssignment(wide);
  EXPECT_EQ(w.rows, (std::vector<int>{0, 1}));
  EXPECT_EQ(w.cols, (std::vector<int>{1, 2}));
  EXPECT_DOUBLE_EQ(w.cost, 4.0);
  const Assignment tall = solveLinearAssignment(wide.transpose());  // queries as rows
  EXPECT_EQ(tall.rows, (std::vector<int>{1, 2}));
  EXPECT_EQ(tall.cols, (std::vector<int>{0, 1}));
  EXPECT_DOUBLE_EQ(tall.cost, 4.0);
}

TEST(LinearAssignment, EqualsEnumerationOnRandomMatrices) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 3.0);
  for (int trial = 0; trial < 60; ++trial) {
    const int rows = 1 + trial % 6, cols = 1 + (trial / 6) % 6;
    Eigen::MatrixXd c(rows, cols);
    for (int r = 0; r < rows; ++r)
      for (int k = 0; k < cols; ++k) c(r, k) = u(rng);
    const Assignment a = solveLinearAssignment(c);
    ASSERT_EQ(a.rows.size(), static_cast<std::size_t>(std::min(rows, cols)));
    std::vector<int> used_cols = a.cols;
    std::sort(used_cols.begin(), used_cols.end());
    EXPECT_EQ(std::adjacent_find(used_cols.begin(), used_cols.end()), used_cols.end()) << "a column used twice";
    EXPECT_TRUE(std::is_sorted(a.rows.begin(), a.rows.end()));
    EXPECT_NEAR(a.cost, bruteForceCost(c), 1e-12) << rows << " x " << cols << " trial " << trial;
  }
}

TEST(LinearAssignment, EmptyAndNonFiniteCosts) {
  EXPECT_TRUE(solveLinearAssignment(Eigen::MatrixXd(0, 5)).rows.empty());
  EXPECT_TRUE(solveLinearAssignment(Eigen::MatrixXd(3, 0)).cols.empty());
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(2, 2);
  c(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(solveLinearAssignment(c), std::invalid_argument);
}

}  // namespace
}  // namespace occloop
