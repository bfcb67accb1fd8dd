#pragma once
// What an oracle could not have seen, taken out of an observation: the closed loop's visibility
// option (the synthetic logs record the same facts as a box's num_lidar_pts and the volume's
// camera mask).
//
//   boxes      a box holding fewer than `min_lidar_points` points of a simulated LIDAR_TOP sweep
//              (the rig's beams, dropout and range noise) is dropped: nuScenes' boxes with no
//              LiDAR return
//   occupancy  at `occupancy_level: voxel`, an occupied voxel that no camera ray reaches becomes
//              free (Occ3D's camera mask: the free voxels a ray passes and the first occupied one
//              it hits), so of a stopped car only the faces the cameras see stay; at `object`, an
//              object (an actor, or a static object of the world) any of whose voxels a camera
//              sees keeps all of them, closer to what a model that completes shapes outputs, and
//              an unseen object goes entirely (the ground and what belongs to no object as at
//              `voxel`); the mask stays on the volume
//
// The sweep's draws are seeded by the observation's sample token, so an episode sees the same
// sweeps in every run.

#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "perception/sources/perception_source.hpp"
#include "sim/sensors/sensor_rig.hpp"
#include "sim/world/actor_shapes.hpp"
#include "sim/world/world.hpp"

namespace occloop {

struct VisibilityParams {
  bool boxes = false;      // drop boxes with no LiDAR return
  bool occupancy = false;  // free the occupied voxels outside the cameras' visibility mask
  std::string occupancy_level = "voxel";  // voxel | object: what a seen voxel keeps (see above)
  int min_lidar_points = 1;
  int pixel_stride = 8;           // camera rays through every n-th pixel of the full-size images
  double camera_range_m = 80.0;   // camera rays end here
  std::string sensor_rig = "configs/sensors/nuscenes_rig.yaml";  // relative: to the experiment or the project
  bool any() const { return boxes || occupancy; }
  template <class A>
  void visit(A& a) {
    a("boxes", boxes);
    a("occupancy", occupancy);
    a.oneOf("occupancy_level", occupancy_level, {"voxel", "object"});
    a("min_lidar_points", min_lidar_points, Domain::closed(1, 100000));
    a("pixel_stride", pixel_stride, Domain::closed(1, 1000));
    a("camera_range_m", camera_range_m, Domain::openClosed(0, 1000));
    a("sensor_rig", sensor_rig);
  }
};

// What the filter removed from one observation.
struct VisibilityStats {
  int boxes_dropped = 0;
  std::int64_t voxels_freed = 0;
  std::int64_t lidar_points = 0;
};

class VisibilityFilter {
 public:
  // Keeps a reference to `world`. Throws std::invalid_argument for a non-positive stride, range or
  // point count.
  VisibilityFilter(const World& world, SensorRig rig, VisibilityParams params);

  // Removes from `o` (ego-frame boxes and an ego-frame occupancy volume, as observe() builds them)
  // what the rig at o.global_from_ego could not see among the static world and `shapes` (the
  // actors at the observation's time). Sets o.ego_from_lidar to the rig's.
  VisibilityStats apply(Observation& o, const std::vector<ActorShape>& shapes) const;

  const VisibilityParams& params() const { return params_; }

 private:
  int dropUnseenBoxes(Observation& o, const std::vector<ActorShape>& shapes, std::int64_t& points) const;
  std::int64_t freeUnseenVoxels(OccupancyVolume& volume, const SE3& volume_from_ego, const SE3& world_from_ego,
                                const std::vector<ActorShape>& shapes) const;
  // Marks in `keep` every voxel of each object with a seen occupied voxel (`keep` holds the mask).
  void keepSeenObjects(const OccupancyVolume& volume, const SE3& volume_from_world, const std::vector<ActorShape>& shapes,
                       std::vector<std::uint8_t>& keep) const;

  const World& world_;
  SensorRig rig_;
  VisibilityParams params_;
  std::vector<PinholeCamera> cameras_;  // full size
  std::vector<WorldPart> static_parts_;
  std::vector<double> static_reach_;    // per static part: its centre's distance to its farthest corner (xy)
  std::vector<std::size_t> static_object_;  // per static part: its object's index in world_.objects
};

}  // namespace occloop
