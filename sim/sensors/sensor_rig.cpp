#include "sim/sensors/sensor_rig.hpp"

#include "core/config/yaml_config.hpp"

namespace occloop {

PinholeCamera CameraSpec::camera(double scale) const {
  PinholeCamera cam;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) cam.intrinsic(r, c) = intrinsic[r * 3 + c];
  }
  cam.width = width;
  cam.height = height;
  cam.ego_from_camera = SE3::fromNuScenes(translation, rotation);
  return scale == 1.0 ? cam : cam.scaled(scale);
}

SensorRig SensorRig::load(const std::filesystem::path& yaml) {
  SensorRig rig = loadYamlFile<SensorRig>(yaml);
  if (rig.cameras.empty()) throw ConfigError(yaml.string() + ": the rig has no cameras");
  return rig;
}

}  // namespace occloop
