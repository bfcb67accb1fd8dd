#include "sim/closedloop/traffic_backend.hpp"

#include <cmath>

#include "core/vehicle/vehicle_params.hpp"
#include "sim/closedloop/closed_loop_metrics.hpp"
#include "sim/closedloop/log_traffic.hpp"
#include "sim/closedloop/sumo_traffic.hpp"

namespace occloop {

char TrafficBackend::signalState(const std::string&, int) const { return 'G'; }

Registry<TrafficFactory>& trafficRegistry() {
  static Registry<TrafficFactory> registry("traffic backend");
  return registry;
}

void registerBuiltinTraffic() {
  registerSumoTraffic();
  registerLogTraffic();
}

std::vector<std::string> trafficBackendNames() {
  registerBuiltinTraffic();
  return trafficRegistry().names();
}

std::unique_ptr<TrafficBackend> makeTrafficBackend(const std::string& name, const TrafficContext& context) {
  registerBuiltinTraffic();
  return trafficRegistry().get(name)(context);
}

std::string trafficBackendFor(const ScenarioConfig& scenario, const std::string& configured) {
  if (configured != "scenario") return configured;
  return scenario.mode == "non_reactive" ? "sumo_replay" : "sumo_reactive";
}

BicycleState bicycleOf(const ActorState& a) {
  BicycleState s;
  const Eigen::Vector2d dir(std::cos(a.yaw), std::sin(a.yaw));
  const Eigen::Vector2d rear = a.center.head<2>() - egoVehicle().center_ahead_of_rear_axle * dir;
  s.x = rear.x();
  s.y = rear.y();
  s.yaw = a.yaw;
  s.speed = a.speed;
  return s;
}

Eigen::Vector2d bodyCentre(const BicycleState& s) { return egoBox(s).center.head<2>(); }

}  // namespace occloop
