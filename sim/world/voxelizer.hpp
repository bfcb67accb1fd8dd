#pragma once
// Exact semantic occupancy of the world at any voxel grid: a voxel takes the class of the part
// whose box holds its centre (actors over static objects over the ground); the ground class fills
// the layer holding the ground plane. Voxels of moving actors carry their velocity as flow
// (vx, vy in the volume frame).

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

// Adds the parts' voxels to a volume (used by voxelize; exposed for tests).
void voxelizeParts(const std::vector<WorldPart>& parts, const SE3& volume_from_world, const Eigen::Vector2f& flow,
                   OccupancyVolume& volume);

}  // namespace occloop
