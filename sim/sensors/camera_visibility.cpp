#include "sim/sensors/camera_visibility.hpp"

#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>

namespace occloop {
namespace {

// Walks voxels along o + t d (volume frame) until the first occupied one; marks them visible.
void walk(OccupancyVolume& v, std::vector<std::uint8_t>& mask, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
          double max_t) {
  const VoxelGridSpec& s = v.spec();
  // Clip the ray to the grid's box.
  double t0 = 0.0, t1 = max_t;
  const Eigen::Vector3d lo = s.min, hi = s.max();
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
  Eigen::Vector3i idx = s.floorIndex(p).cwiseMax(0).cwiseMin(s.dims - Eigen::Vector3i::Ones());
  Eigen::Vector3i step;
  Eigen::Vector3d t_max, t_delta;
  const double inf = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    step[a] = d[a] > 0 ? 1 : -1;
    if (std::abs(d[a]) < 1e-12) {
      t_max[a] = inf;
      t_delta[a] = inf;
    } else {
      const double boundary = s.min[a] + (idx[a] + (d[a] > 0 ? 1 : 0)) * s.voxel_size[a];
      t_max[a] = (boundary - o[a]) / d[a];
      t_delta[a] = s.voxel_size[a] / std::abs(d[a]);
    }
  }
  const std::uint8_t free = v.freeLabel();
  while (true) {
    const std::int64_t flat = s.flatIndex(idx);
    mask[flat] = 1;
    if (v.labels()[flat] != free) return;  // the first occupied voxel is seen, nothing behind it
    int a = 0;
    if (t_max[1] < t_max[a]) a = 1;
    if (t_max[2] < t_max[a]) a = 2;
    if (t_max[a] > t1) return;
    idx[a] += step[a];
    if (idx[a] < 0 || idx[a] >= s.dims[a]) return;
    t_max[a] += t_delta[a];
  }
}

}  // namespace

void markCameraVisibility(OccupancyVolume& volume, const std::vector<PinholeCamera>& cameras, const SE3& volume_from_ego,
                          int pixel_stride, double max_range_m) {
  auto& mask = volume.enableCameraMask(0);
  const int stride = std::max(1, pixel_stride);
  for (const PinholeCamera& cam : cameras) {
    const SE3 volume_from_camera = volume_from_ego * cam.ego_from_camera;
    const Eigen::Vector3d o = volume_from_camera.translation();
    const int rows = (cam.height + stride - 1) / stride;
    // Rows in parallel: rays write only 1s into the mask, so concurrent writes agree.
    tbb::parallel_for(0, rows, [&](int r) {
      const double v = r * stride + 0.5 * stride;
      for (int u = stride / 2; u < cam.width; u += stride) {
        const Eigen::Vector3d d = volume_from_camera.rotate(cam.rayThrough({u, v}));
        walk(volume, mask, o, d, max_range_m);
      }
    });
  }
}

}  // namespace occloop
