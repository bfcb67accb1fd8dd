#include "core/math/linear_assignment.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace occloop {

namespace {

// Rows <= columns: every row is assigned. Returns the column of each row.
std::vector<int> assignRows(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(a.cols());
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // 1-based arrays; column 0 is the virtual start of each augmenting path.
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
  std::vector<int> row_of(m + 1, 0), way(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    row_of[0] = i;
    int j0 = 0;
    std::vector<double> min_to(m + 1, kInf);
    std::vector<char> used(m + 1, 0);
    do {  // Dijkstra over columns on the reduced costs until a free column is reached
      used[j0] = 1;
      const int i0 = row_of[j0];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double reduced = a(i0 - 1, j - 1) - u[i0] - v[j];
        if (reduced < min_to[j]) min_to[j] = reduced, way[j] = j0;
        if (min_to[j] < delta) delta = min_to[j], j1 = j;
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) u[row_of[j]] += delta, v[j] -= delta;
        else min_to[j] -= delta;
      }
      j0 = j1;
    } while (row_of[j0] != 0);
    do {  // flip the path's assignments
      const int j1 = way[j0];
      row_of[j0] = row_of[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> col_of(static_cast<std::size_t>(n), -1);
  for (int j = 1; j <= m; ++j) {
    if (row_of[j] > 0) col_of[static_cast<std::size_t>(row_of[j] - 1)] = j - 1;
  }
  return col_of;
}

}  // namespace

Assignment solveLinearAssignment(const Eigen::MatrixXd& cost) {
  if (!cost.allFinite()) throw std::invalid_argument("solveLinearAssignment: the cost matrix has a non-finite entry");
  Assignment out;
  if (cost.rows() == 0 || cost.cols() == 0) return out;
  const bool transposed = cost.rows() > cost.cols();
  const std::vector<int> match = assignRows(transposed ? Eigen::MatrixXd(cost.transpose()) : cost);
  std::vector<std::pair<int, int>> pairs;
  for (std::size_t k = 0; k < match.size(); ++k) {
    const int a = static_cast<int>(k), b = match[k];
    pairs.emplace_back(transposed ? b : a, transposed ? a : b);
  }
  std::sort(pairs.begin(), pairs.end());
  for (const auto& [r, c] : pairs) {
    out.rows.push_back(r);
    out.cols.push_back(c);
    out.cost += cost(r, c);
  }
  return out;
}

}  // namespace occloop
