#include "sim/sensors/observation_cameras.hpp"

#include <algorithm>
#include <stdexcept>

#include "sim/sensors/camera_render.hpp"
#include "sim/sensors/ray_caster.hpp"

namespace occloop {

namespace {

const CameraSpec* rigCamera(const SensorRig& rig, const std::string& channel) {
  const auto spec = std::find_if(rig.cameras.begin(), rig.cameras.end(), [&](const CameraSpec& c) { return c.channel == channel; });
  return spec == rig.cameras.end() ? nullptr : &*spec;
}

}  // namespace

std::string cameraRequestProblem(const SensorRig& rig, const CameraRequest& request) {
  if (request.width < 1 || request.height < 1) return "cameras: the request has no image size";
  for (const auto& channel : request.channels) {
    if (!rigCamera(rig, channel)) return "cameras: the sensor rig has no camera " + channel;
  }
  return "";
}

ObservationCameras::ObservationCameras(const World& world, const SensorRig& rig, const CameraRequest& request)
    : world_(world), channels_(request.channels), ego_from_lidar_(rig.lidar.egoFromLidar()) {
  if (const std::string problem = cameraRequestProblem(rig, request); !problem.empty()) throw std::invalid_argument(problem);
  for (const auto& channel : request.channels) {
    PinholeCamera cam = rigCamera(rig, channel)->camera();
    // Scale the image to the request (the two axes apart: 1600 x 900 to 200 x 112 is not one factor).
    const double sx = static_cast<double>(request.width) / cam.width, sy = static_cast<double>(request.height) / cam.height;
    cam.intrinsic.row(0) *= sx;
    cam.intrinsic.row(1) *= sy;
    cam.width = request.width;
    cam.height = request.height;
    cameras_.push_back(cam);
  }
  for (const auto& obj : world_.objects) static_parts_.insert(static_parts_.end(), obj.parts.begin(), obj.parts.end());
}

void ObservationCameras::render(Observation& o, const std::vector<ActorShape>& shapes) const {
  std::vector<WorldPart> parts = static_parts_;
  for (const auto& s : shapes) parts.insert(parts.end(), s.parts.begin(), s.parts.end());
  const RayScene scene(std::move(parts), &world_.ground);
  o.ego_from_lidar = ego_from_lidar_;
  o.cameras.clear();
  for (std::size_t c = 0; c < cameras_.size(); ++c) {
    const PinholeCamera& cam = cameras_[c];
    Eigen::Matrix4d k = Eigen::Matrix4d::Identity();
    k.topLeftCorner<3, 3>() = cam.intrinsic;
    o.cameras.push_back({channels_[c], renderCamera(scene, cam, o.global_from_ego * cam.ego_from_camera).rgb,
                         k * cam.ego_from_camera.inverse().matrix()});
  }
}

}  // namespace occloop
