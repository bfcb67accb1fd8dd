#pragma once
// A camera source's images in the closed loop: the rig's cameras of a CameraRequest rendered from
// the simulated world (renderCamera: the static world and the actors' shapes) at the request's
// size, which is the model's input size, so no pixel is rendered that the model would discard.

#include <string>
#include <vector>

#include "perception/sources/perception_source.hpp"
#include "sim/sensors/sensor_rig.hpp"
#include "sim/world/actor_shapes.hpp"
#include "sim/world/world.hpp"

namespace occloop {

// What keeps the rig from serving the request ("cameras: the sensor rig has no camera X", or a
// request without a positive size), or "" when nothing does.
std::string cameraRequestProblem(const SensorRig& rig, const CameraRequest& request);

class ObservationCameras {
 public:
  // Keeps a reference to `world`. Throws std::invalid_argument with cameraRequestProblem's reason.
  ObservationCameras(const World& world, const SensorRig& rig, const CameraRequest& request);
  // Sets o.cameras (the request's channels, at o.global_from_ego) and o.ego_from_lidar (the rig's),
  // the world's static parts and `shapes` (the actors at the observation's time) in view.
  void render(Observation& o, const std::vector<ActorShape>& shapes) const;

 private:
  const World& world_;
  std::vector<std::string> channels_;
  std::vector<PinholeCamera> cameras_;  // at the request's size
  SE3 ego_from_lidar_;
  std::vector<WorldPart> static_parts_;
};

}  // namespace occloop
