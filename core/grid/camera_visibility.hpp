#pragma once
// The camera-visibility mask of an occupancy volume with Occ3D's meaning: a voxel is visible when
// a camera ray reaches it — the free voxels the ray passes through and the first occupied voxel it
// hits. Rays go through every `pixel_stride`-th pixel of each camera and walk the voxel grid
// (3-D DDA, core/grid/voxel_traversal.hpp), camera after camera, the image rows in parallel.

#include <vector>

#include "core/geometry/camera.hpp"
#include "core/grid/occupancy_volume.hpp"

namespace occloop {

// `volume_from_ego` maps the ego frame (where each camera's ego_from_camera lives) into the volume.
// Marks into the volume's camera mask (enabled, all 0, when it has none), so cameras at different
// ego poses can be added one call each.
void markCameraVisibility(OccupancyVolume& volume, const std::vector<PinholeCamera>& cameras, const SE3& volume_from_ego,
                          int pixel_stride = 8, double max_range_m = 80.0);

}  // namespace occloop
