#pragma once
// Exact sums of a BEV layer over a rotated rectangle on the grid, in O(rows covered).
//
// A cell belongs to the rectangle when its centre lies inside it (the rule the ST-P3 metric's
// 32-cell ego box follows). Each layer is turned into row prefix sums once per plan() call;
// a rectangle then costs, per grid row it covers, one interval computation and two lookups.

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/grid/voxel_grid.hpp"

namespace occloop {

// The ego box relative to the rear axle, heading +x.
struct EgoFootprint {
  double length = 4.084;
  double width = 1.85;
  double center_ahead_of_rear_axle = 1.44;  // LIDAR_TOP 0.94 m ahead + the metric's 0.5 m

  template <class A>
  void visit(A& a) {
    a("length", length);
    a("width", width);
    a("center_ahead_of_rear_axle", center_ahead_of_rear_axle);
  }
};

// A rotated rectangle in the grid frame.
struct OrientedRect {
  double cx, cy;    // centre
  double cos_yaw, sin_yaw;
  double half_length, half_width;
};

// The rectangle of a footprint at rear-axle pose (x, y, yaw), grown by `margin` on every side
// and shifted `ahead` metres along the heading.
OrientedRect footprintRect(const EgoFootprint& fp, double x, double y, double yaw, double margin = 0.0,
                           double ahead = 0.0);

// Calls f(j, i0, i1) for every grid row j the rectangle covers, with the inclusive column range of
// the cells whose centres lie inside it.
template <class F>
void forEachRectRow(const BevGridSpec& grid, const OrientedRect& r, F&& f);

// Row prefix sums of one layer (cell (i, j) at j * nx + i).
class LayerPrefixSum {
 public:
  LayerPrefixSum() = default;
  LayerPrefixSum(const float* layer, const BevGridSpec& grid) { build(layer, grid); }
  void build(const float* layer, const BevGridSpec& grid);

  // Sum of the layer over the cells whose centres lie inside `r`.
  float sum(const OrientedRect& r) const;
  // How many cells the rectangle covers (the same cells `sum` adds).
  int count(const OrientedRect& r) const;
  const BevGridSpec& grid() const { return grid_; }

 private:
  BevGridSpec grid_;
  std::vector<float> prefix_;  // ny rows of nx + 1
};

namespace footprint_detail {
// Narrows [lo, hi] to the x where |alpha + beta x| <= h; false when empty.
inline bool slab(double alpha, double beta, double h, double& lo, double& hi) {
  if (beta < 1e-12 && beta > -1e-12) return alpha <= h && alpha >= -h;
  double a = (-h - alpha) / beta, b = (h - alpha) / beta;
  if (a > b) std::swap(a, b);
  lo = std::max(lo, a);
  hi = std::min(hi, b);
  return lo <= hi;
}
}  // namespace footprint_detail

template <class F>
void forEachRectRow(const BevGridSpec& g, const OrientedRect& r, F&& f) {
  const double res = g.resolution, inv = 1.0 / res;
  const double ext_y = std::abs(r.sin_yaw) * r.half_length + std::abs(r.cos_yaw) * r.half_width;
  const int j0 = std::max(0, static_cast<int>(std::ceil((r.cy - ext_y - g.min_y) * inv - 0.5)));
  const int j1 = std::min(g.ny - 1, static_cast<int>(std::floor((r.cy + ext_y - g.min_y) * inv - 0.5)));
  for (int j = j0; j <= j1; ++j) {
    const double dy = g.min_y + (j + 0.5) * res - r.cy;
    // Along the heading: u = cos (x - cx) + sin dy; across: w = -sin (x - cx) + cos dy.
    double lo = -1e30, hi = 1e30;
    if (!footprint_detail::slab(r.sin_yaw * dy - r.cos_yaw * r.cx, r.cos_yaw, r.half_length, lo, hi)) continue;
    if (!footprint_detail::slab(r.cos_yaw * dy + r.sin_yaw * r.cx, -r.sin_yaw, r.half_width, lo, hi)) continue;
    const int i0 = std::max(0, static_cast<int>(std::ceil((lo - g.min_x) * inv - 0.5)));
    const int i1 = std::min(g.nx - 1, static_cast<int>(std::floor((hi - g.min_x) * inv - 0.5)));
    if (i0 <= i1) f(j, i0, i1);
  }
}

}  // namespace occloop
