#pragma once
// The ego vehicle's geometry and steering limits, from configs/vehicle/nuscenes_ego.yaml (compiled
// into the program, so the numbers have one home). Every part that needs the ego's size reads
// egoVehicle(); a run may load another vehicle file with loadYamlFile<VehicleParams>.

#include <string>

namespace occloop {

struct VehicleParams {
  double length = 0.0;  // m; 0 until loaded: the defaults come from the vehicle file alone
  double width = 0.0;
  double height = 0.0;
  double center_ahead_of_rear_axle = 0.0;  // box centre ahead of the rear-axle midpoint (the ego pose)
  double wheelbase = 0.0;
  double max_steering_angle = 0.0;  // rad, front-wheel angle
  double max_steering_rate = 0.0;   // rad/s
  template <class A>
  void visit(A& a) {
    a.required("length", length);
    a.required("width", width);
    a.required("height", height);
    a.required("center_ahead_of_rear_axle", center_ahead_of_rear_axle);
    a.required("wheelbase", wheelbase);
    a.required("max_steering_angle", max_steering_angle);
    a.required("max_steering_rate", max_steering_rate);
  }
  // Throws ConfigError naming `source` and the field when a size or limit is not positive and finite.
  void validate(const std::string& source) const;
};

// The default ego (configs/vehicle/nuscenes_ego.yaml as built), parsed once.
const VehicleParams& egoVehicle();

// The text of the built-in vehicle file (for results folders and tests).
const char* egoVehicleYaml();

}  // namespace occloop
