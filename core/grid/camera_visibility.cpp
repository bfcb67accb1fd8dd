#include "core/grid/camera_visibility.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>

#include "core/grid/voxel_traversal.hpp"

namespace occloop {

void markCameraVisibility(OccupancyVolume& volume, const std::vector<PinholeCamera>& cameras, const SE3& volume_from_ego,
                          int pixel_stride, double max_range_m) {
  auto& mask = volume.enableCameraMask(0);
  const std::vector<std::uint8_t>& labels = volume.labels();
  const std::uint8_t free = volume.freeLabel();
  const int stride = std::max(1, pixel_stride);
  for (const PinholeCamera& cam : cameras) {
    const SE3 volume_from_camera = volume_from_ego * cam.ego_from_camera;
    const Eigen::Vector3d o = volume_from_camera.translation();
    const int rows = (cam.height + stride - 1) / stride;
    auto mark_row = [&](int r) {
      const double v = r * stride + 0.5 * stride;
      for (int u = stride / 2; u < cam.width; u += stride) {
        const Eigen::Vector3d d = volume_from_camera.rotate(cam.rayThrough({u, v}));
        // The first occupied voxel is seen, nothing behind it.
        traverseVoxels(volume.spec(), o, d, max_range_m, [&](std::int64_t flat) {
          mask[flat] = 1;
          return labels[flat] == free;
        });
      }
    };
    // Rows in parallel: rays write only 1s into the mask, so concurrent writes agree. Isolated: a
    // caller that runs this inside a parallel loop of its own (annotate-occ's scenes) must not have
    // this thread take up another of its iterations while it waits for the rows.
    tbb::this_task_arena::isolate([&] { tbb::parallel_for(0, rows, mark_row); });
  }
}

}  // namespace occloop
