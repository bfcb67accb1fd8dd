#pragma once
// Walking a ray through a voxel grid (3-D DDA, Amanatides & Woo): the voxels the segment
// o + t d, t in [0, t_end], crosses inside the grid, in the order it crosses them. Camera and
// LiDAR visibility masks are both made of such walks.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "core/grid/voxel_grid.hpp"

namespace occloop {

// Calls `visit(flat_index)` for each voxel of `spec` that o + t d crosses for t in [0, t_end]
// (d need not be unit; t is in units of |d|), nearest first, until the segment leaves the grid
// or `visit` returns false. A segment that misses the grid visits nothing.
template <class Visit>
void traverseVoxels(const VoxelGridSpec& spec, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_end,
                    Visit&& visit) {
  // Clip the segment to the grid's box.
  double t0 = 0.0, t1 = t_end;
  const Eigen::Vector3d lo = spec.min, hi = spec.max();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (o[a] < lo[a] || o[a] > hi[a]) return;
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return;
  const Eigen::Vector3d p = o + (t0 + 1e-9) * d;
  Eigen::Vector3i idx = spec.floorIndex(p).cwiseMax(0).cwiseMin(spec.dims - Eigen::Vector3i::Ones());
  Eigen::Vector3i step;
  Eigen::Vector3d t_max, t_delta;
  const double inf = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    step[a] = d[a] > 0 ? 1 : -1;
    if (std::abs(d[a]) < 1e-12) {
      t_max[a] = inf;
      t_delta[a] = inf;
    } else {
      const double boundary = spec.min[a] + (idx[a] + (d[a] > 0 ? 1 : 0)) * spec.voxel_size[a];
      t_max[a] = (boundary - o[a]) / d[a];
      t_delta[a] = spec.voxel_size[a] / std::abs(d[a]);
    }
  }
  while (true) {
    if (!visit(spec.flatIndex(idx))) return;
    int a = 0;
    if (t_max[1] < t_max[a]) a = 1;
    if (t_max[2] < t_max[a]) a = 2;
    if (t_max[a] > t1) return;
    idx[a] += step[a];
    if (idx[a] < 0 || idx[a] >= spec.dims[a]) return;
    t_max[a] += t_delta[a];
  }
}

}  // namespace occloop
