#pragma once
// What the ego may know at time t, built from the simulated world: one function for the synthetic
// log writer and the closed loop, so that a row sees the same kind of observation in both loops.
//
//   sceneShapes   every actor's exact shape (SUMO's vehicles and persons and the world's walkers),
//                 the ego and SUMO-only stand-ins (isStandIn) left out
//   observe       the Observation at the ego: GT boxes of the actors and static detection-class
//                 objects (ego frame, velocities in the ego frame), the exact occupancy of the world
//                 (every part: loads, cranes, cones, buildings, ground) with flow, the map layers
//                 rasterized from the town's map expansion (with the closed loop's virtual walls
//                 of red lights), and the ego's state and route

#include <string>
#include <vector>

#include "core/formats/nuscenes/map_expansion.hpp"
#include "perception/sources/perception_source.hpp"
#include "sim/world/actor_shapes.hpp"
#include "sim/world/world.hpp"

namespace occloop {

std::vector<ActorShape> sceneShapes(const World& world, const std::vector<ActorState>& actors, double time_s,
                                    const std::string& ego_id);
// The same with these walkers instead of the world's (a closed-loop episode's, whose crossings
// start when the ego comes near).
std::vector<ActorShape> sceneShapes(const std::vector<Walker>& walkers, const std::vector<ActorState>& actors,
                                    double time_s, const std::string& ego_id);

struct ObserveParams {
  AnnotationPolicy annotation = AnnotationPolicy::Body;  // what a box covers (body: what a detector outputs)
  double box_range_m = 60.0;                            // boxes farther from the ego are left out
  bool occupancy = true;                                // voxelize the exact occupancy
  double occupancy_range_m = 0.0;                       // > 0: columns farther from the ego are free
  std::string occupancy_grid = "openocc_v1";            // a VoxelGridSpec preset, in the ego frame
};

struct EgoObservation {
  std::string scene;
  std::int64_t timestamp_us = 0;
  SE3 world_from_ego;  // rear-axle midpoint on the ground
  EgoState state;
  Route route;
  std::vector<std::vector<Eigen::Vector2d>> stop_walls;  // world-frame rings drawn into map.stop_wall
};

Observation observe(const World& world, const nuscenes::MapExpansion& map, const std::vector<ActorShape>& shapes,
                    const EgoObservation& ego, const ObserveParams& params = {});
// The same, voxelizing into `recycled` (the volume of an earlier observation that its user is
// done with): the closed loop saves allocating and zeroing a volume at every replan.
Observation observe(const World& world, const nuscenes::MapExpansion& map, const std::vector<ActorShape>& shapes,
                    const EgoObservation& ego, const ObserveParams& params, OccupancyVolume&& recycled);

}  // namespace occloop
