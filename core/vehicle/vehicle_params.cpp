#include "core/vehicle/vehicle_params.hpp"

#include <cmath>

#include "core/config/yaml_config.hpp"
#include "core/vehicle/vehicle_yaml.hpp"  // generated from configs/vehicle/nuscenes_ego.yaml

namespace occloop {

void VehicleParams::validate(const std::string& source) const {
  const std::pair<const char*, double> fields[] = {{"length", length},
                                                   {"width", width},
                                                   {"height", height},
                                                   {"wheelbase", wheelbase},
                                                   {"max_steering_angle", max_steering_angle},
                                                   {"max_steering_rate", max_steering_rate}};
  for (const auto& [key, value] : fields) {
    if (!(std::isfinite(value) && value > 0)) {
      throw ConfigError(source + ": vehicle '" + key + "' must be positive and finite, got " + std::to_string(value));
    }
  }
  if (!std::isfinite(center_ahead_of_rear_axle)) throw ConfigError(source + ": vehicle 'center_ahead_of_rear_axle' is not finite");
}

const char* egoVehicleYaml() { return kEgoVehicleYaml; }

const VehicleParams& egoVehicle() {
  static const VehicleParams params = [] {
    auto p = loadYamlString<VehicleParams>(kEgoVehicleYaml, kEgoVehicleYamlSource);
    p.validate(kEgoVehicleYamlSource);
    return p;
  }();
  return params;
}

}  // namespace occloop
