#pragma once
// The linear assignment problem (scipy.optimize.linear_sum_assignment's): for an R x C cost
// matrix, the min(R, C) row -> column pairs, no row or column used twice, of least total cost.
// DETR-style detection heads match their queries to the ground-truth boxes with it.
//
// Shortest augmenting paths with dual potentials (the Hungarian method in Jonker and Volgenant's
// form), O(min(R, C)^2 max(R, C)).

#include <Eigen/Core>
#include <vector>

namespace occloop {

struct Assignment {
  std::vector<int> rows, cols;  // pairs (rows[i], cols[i]), rows ascending
  double cost = 0.0;
};

// Throws std::invalid_argument for a non-finite cost. An empty side gives no pairs.
Assignment solveLinearAssignment(const Eigen::MatrixXd& cost);

}  // namespace occloop
