#pragma once
// Exact semantic occupancy of the world at any voxel grid: a voxel takes the class of every part
// whose box overlaps it with positive volume (a box that only touches a voxel's face, or an edge,
// leaves it free), so a crane's boom between two layers' centres marks both layers; actors win
// over static objects, which win over the ground. The ground is a plane of no thickness: its class
// fills, in each column, the voxel whose half-open height range [lo, lo + size) holds the plane,
// so where the plane lies on a boundary (z = 0 in an ego-frame grid) the layer above it. Voxels of
// moving actors carry their velocity as flow (vx, vy in the volume frame).

#include "core/grid/occupancy_volume.hpp"
#include "sim/world/actor_shapes.hpp"
#include "sim/world/world.hpp"

namespace occloop {

struct VoxelizeRequest {
  VoxelGridSpec spec;
  VolumeFrame frame = VolumeFrame::Ego;
  SE3 world_from_volume;  // e.g. world_from_ego, or world_from_lidar for OpenOcc v1
  bool with_flow = true;
};

OccupancyVolume voxelize(const World& world, const std::vector<ActorShape>& actors, const VoxelizeRequest& request);
// The same into `volume`, reusing its buffers where its grid, frame and scheme are the request's
// (a loop that voxelizes every step saves allocating and zeroing megabytes each time); whatever it
// held before is overwritten (masks dropped).
void voxelizeInto(const World& world, const std::vector<ActorShape>& actors, const VoxelizeRequest& request,
                  OccupancyVolume& volume);

// The flat indices (sorted) of the voxels of `spec` that a part overlaps with positive volume
// (a shell: outside its hollow). Upright boxes (their z axis the volume's) are cut into rows of
// their footprint; other boxes, or every box with `separating_axes_only`, take the
// separating-axis test per voxel: both give the same voxels (exposed for tests).
std::vector<std::int64_t> overlappedVoxels(const WorldPart& part, const SE3& volume_from_world, const VoxelGridSpec& spec,
                                           bool separating_axes_only = false);

// Adds the parts' voxels to a volume (used by voxelize; exposed for tests).
void voxelizeParts(const std::vector<WorldPart>& parts, const SE3& volume_from_world, const Eigen::Vector2f& flow,
                   OccupancyVolume& volume);

}  // namespace occloop
