#pragma once
// The cell of a regular raster that holds a coordinate: floor((v - origin) / resolution), bit for
// bit, at the cost of a multiplication. The product with the inverse resolution lies within
// 2e-7 cells of the quotient for indices below 1e9, so away from a cell's edges (1e-6 cells) both
// fall in the same cell; near an edge, or far out, the division decides as before (beyond int's
// range, and for NaN, INT_MIN).

#include <cmath>
#include <limits>

namespace occloop {

class CellIndexer {
 public:
  CellIndexer() = default;
  CellIndexer(double origin, double resolution) : origin_(origin), resolution_(resolution), inverse_(1.0 / resolution) {}

  int operator()(double v) const {
    const double offset = v - origin_;
    const double q = offset * inverse_;
    if (q > -kMaxCells && q < kMaxCells) {
      int i = static_cast<int>(q);  // toward zero, then down for negative q
      i -= q < static_cast<double>(i) ? 1 : 0;
      const double fraction = q - static_cast<double>(i);
      if (fraction > kEdge && fraction < 1.0 - kEdge) return i;
    }
    const double cell = std::floor(offset / resolution_);
    // Beyond int's range, or NaN: INT_MIN, outside every raster (what x86 made of the cast before).
    if (!(cell >= double(std::numeric_limits<int>::min()) && cell <= double(std::numeric_limits<int>::max()))) {
      return std::numeric_limits<int>::min();
    }
    return static_cast<int>(cell);
  }

 private:
  static constexpr double kMaxCells = 1e9;
  static constexpr double kEdge = 1e-6;
  double origin_ = 0.0, resolution_ = 1.0, inverse_ = 1.0;
};

}  // namespace occloop
