#pragma once
// Exact sums of a BEV layer over a rotated rectangle on the grid, in O(rows covered).
//
// A cell belongs to the rectangle when its centre lies inside it (the rule the ST-P3 metric's
// 32-cell ego box follows). Each layer is turned into row prefix sums once per plan() call;
// a rectangle then costs, per grid row it covers, one interval computation and two lookups.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/config/domain.hpp"
#include "core/vehicle/vehicle_params.hpp"
#include "core/grid/voxel_grid.hpp"

namespace occloop {

// The ego box relative to the rear axle, heading +x.
// The ego's rectangle for costs and metrics; defaults from the vehicle file (configs/vehicle).
struct EgoFootprint {
  double length = egoVehicle().length;
  double width = egoVehicle().width;
  double center_ahead_of_rear_axle = egoVehicle().center_ahead_of_rear_axle;

  template <class A>
  void visit(A& a) {
    a("length", length, Domain::openClosed(0, 30));
    a("width", width, Domain::openClosed(0, 10));
    a("center_ahead_of_rear_axle", center_ahead_of_rear_axle, Domain::closed(-15, 15));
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
// The same with the heading's cosine and sine already known.
inline OrientedRect footprintRect(const EgoFootprint& fp, double x, double y, double cos_yaw, double sin_yaw,
                                  double margin, double ahead) {
  const double along = fp.center_ahead_of_rear_axle + ahead;
  return {x + cos_yaw * along, y + sin_yaw * along, cos_yaw, sin_yaw, 0.5 * fp.length + margin,
          0.5 * fp.width + margin};
}

// A rectangle's shape relative to a pose: half sizes, and how far its centre lies ahead of the pose
// along the heading. Many poses with one shape are summed in one batch.
struct RectShape {
  double half_length, half_width, along;
};
inline RectShape footprintShape(const EgoFootprint& fp, double margin = 0.0, double ahead = 0.0) {
  return {0.5 * fp.length + margin, 0.5 * fp.width + margin, fp.center_ahead_of_rear_axle + ahead};
}

// Poses as parallel arrays (x, y and the heading's cosine and sine).
struct PoseBatch {
  const float* x;
  const float* y;
  const float* cos_yaw;
  const float* sin_yaw;
  int n;
};

// Calls f(j, i0, i1) for every grid row j the rectangle covers, with the inclusive column range of
// the cells whose centres lie inside it.
template <class F>
void forEachRectRow(const BevGridSpec& grid, const OrientedRect& r, F&& f);

// Row prefix sums of one layer, or of two layers interleaved so that one lookup serves both
// (cell (i, j) of a layer at j * nx + i).
class LayerPrefixSum {
 public:
  LayerPrefixSum() = default;
  LayerPrefixSum(const float* layer, const BevGridSpec& grid) { build(layer, grid); }
  LayerPrefixSum(const float* layer0, const float* layer1, const BevGridSpec& grid) { build(layer0, layer1, grid); }
  void build(const float* layer, const BevGridSpec& grid) { buildProduct(layer, nullptr, grid); }
  // Of the cell-wise product of two layers (factor == nullptr: of `layer` alone), without a
  // temporary. Rows are summed in blocks of eight with a fixed association order (vectorised with
  // AVX2 where the CPU has it, the same order in the portable path), so both give the same bits.
  void buildProduct(const float* layer, const float* factor, const BevGridSpec& grid);
  // The portable path of buildProduct (for tests).
  void buildPortable(const float* layer, const float* factor, const BevGridSpec& grid);
  // Two layers (e.g. two static cost maps summed under the same footprints).
  void build(const float* layer0, const float* layer1, const BevGridSpec& grid);
  int channels() const { return channels_; }

  // Sum of layer 0 over the cells whose centres lie inside `r` (double precision).
  float sum(const OrientedRect& r) const;
  // How many cells the rectangle covers (the same cells `sum` adds).
  int count(const OrientedRect& r) const;

  // Batches (single precision; see footprint.cpp for what that means for boundary cells):
  // out[c][p] = the sum of layer c under the rectangle of `shape` at pose p. `out` holds
  // channels() arrays of poses.n. Vectorised (AVX2, chosen at run time) where the CPU has it.
  void sumBatch(const PoseBatch& poses, const RectShape& shape, float* const* out) const;
  void sumBatch(const PoseBatch& poses, const RectShape& shape, float* out) const {
    float* outs[1] = {out};
    sumBatch(poses, shape, outs);
  }
  // The portable path of sumBatch, for tests and CPUs without AVX2; the same results bit for bit.
  void sumBatchScalar(const PoseBatch& poses, const RectShape& shape, float* const* out) const;
  // Whether sumBatch takes the vectorised path on this CPU.
  static bool vectorised();

  const BevGridSpec& grid() const { return grid_; }

 private:
  BevGridSpec grid_;
  int channels_ = 1;
  // ny rows of nx + 1 entries of `channels_` floats; every entry is written by build (no zero fill)
  std::unique_ptr<float[]> prefix_;
  void buildRows(const float* layer, const float* factor, const BevGridSpec& grid, bool vectorised);
  std::size_t capacity_ = 0;
  float* allocate(std::size_t n) {
    if (n > capacity_) {
      prefix_.reset(new float[n]);
      capacity_ = n;
    }
    return prefix_.get();
  }
};

// Which cells of a layer are non-zero, as a summed-area table of counts (exact integers): whether
// a rectangle can hold any of them, in O(1). A rectangle whose box of cells holds none sums to 0
// whatever its rotation, so a sum over it can be skipped (the stopping term's strips, mostly over
// free road).
class NonzeroCounts {
 public:
  void build(const float* layer, const BevGridSpec& grid) { build(std::vector<const float*>{layer}, grid); }
  // Of the cells that are non-zero in any of `layers` (one table for a stack of time steps).
  void build(const std::vector<const float*>& layers, const BevGridSpec& grid);
  // Whether any non-zero cell lies in the axis-aligned box of cells around `r` (one cell wider on
  // every side than the cells whose centres `r` can hold). False: LayerPrefixSum::sum(r) of the
  // same layer would add only zeros.
  bool anyNear(const OrientedRect& r) const;

 private:
  BevGridSpec grid_;
  std::vector<std::int32_t> table_;  // (ny + 1) x (nx + 1): non-zero cells below and left of each corner
};

namespace footprint_detail {
// floor for |x| < 2^20, without a libm call (the build targets baseline x86-64).
inline int fastFloor(double x) { return static_cast<int>(x + 1048576.0) - 1048576; }
inline int fastCeil(double x) { return -fastFloor(-x); }
}  // namespace footprint_detail

template <class F>
void forEachRectRow(const BevGridSpec& g, const OrientedRect& r, F&& f) {
  using footprint_detail::fastCeil;
  using footprint_detail::fastFloor;
  constexpr double kEps = 1e-9;
  const double res = g.resolution, inv = 1.0 / res;
  const double c = r.cos_yaw, s = r.sin_yaw;
  const double ext_y = std::abs(s) * r.half_length + std::abs(c) * r.half_width;
  const int j0 = std::max(0, fastCeil((r.cy - ext_y - g.min_y) * inv - 0.5));
  const int j1 = std::min(g.ny - 1, fastFloor((r.cy + ext_y - g.min_y) * inv - 0.5));
  if (j0 > j1) return;
  // For row j, dy = y_j - cy is linear in j. The cell-centre column range is the intersection of
  //   |c (x - cx) + s dy| <= hl  and  |-s (x - cx) + c dy| <= hw,
  // each an interval of x whose centre moves linearly with dy. All in column-index units.
  const double dy0 = g.min_y + (j0 + 0.5) * res - r.cy;
  const double cx_idx = (r.cx - g.min_x) * inv - 0.5;
  const bool u_vertical = std::abs(c) < kEps, w_vertical = std::abs(s) < kEps;
  const double a_slope = u_vertical ? 0.0 : -s / c * inv, a_half = u_vertical ? 1e30 : r.half_length / std::abs(c) * inv;
  const double b_slope = w_vertical ? 0.0 : c / s * inv, b_half = w_vertical ? 1e30 : r.half_width / std::abs(s) * inv;
  for (int j = j0; j <= j1; ++j) {
    const double dy = dy0 + (j - j0) * res;
    // A constraint that does not depend on x (heading along an axis) restricts the rows only.
    if (u_vertical && std::abs(s * dy) > r.half_length) continue;
    if (w_vertical && std::abs(c * dy) > r.half_width) continue;
    const double ua = cx_idx + a_slope * dy, ub = cx_idx + b_slope * dy;
    const double lo = std::max(ua - a_half, ub - b_half), hi = std::min(ua + a_half, ub + b_half);
    const int i0 = std::max(0, fastCeil(std::max(lo, -1e5)));
    const int i1 = std::min(g.nx - 1, fastFloor(std::min(hi, 1e5)));
    if (i0 <= i1) f(j, i0, i1);
  }
}

}  // namespace occloop
