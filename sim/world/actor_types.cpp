#include "sim/world/actor_types.hpp"

namespace occloop {

const std::vector<ActorType>& actorTypes() {
  static const std::vector<ActorType> kTypes = {
      {"car", "passenger", 4.6, 1.9, 1.5, 0.70, false},
      {"truck", "truck", 8.5, 2.5, 3.4, 0.07, false},
      {"truck_pipes", "truck", 11.0, 2.5, 3.0, 0.05, true},  // pipes 3 m past the bed
      {"bus", "bus", 12.0, 2.55, 3.2, 0.04, false},
      {"trailer", "trailer", 14.0, 2.55, 3.6, 0.02, false},
      {"trailer_overhang", "trailer", 12.5, 2.5, 2.2, 0.03, true},  // a load 1.5 m past the rear
      {"construction_crane", "truck", 10.5, 2.5, 3.2, 0.06, true},  // a boom 3.5 m ahead of the cab
      {"motorcycle", "motorcycle", 2.2, 0.9, 1.4, 0.03, false},
      {"bicycle", "bicycle", 1.8, 0.65, 1.7, 0.03, false},
  };
  return kTypes;
}

const ActorType* findActorType(std::string_view name) {
  for (const auto& t : actorTypes()) {
    if (name == t.name) return &t;
  }
  return nullptr;
}

std::map<std::string, double> defaultVehicleMix() {
  std::map<std::string, double> mix;
  for (const auto& t : actorTypes()) mix[t.name] = t.traffic_share;
  return mix;
}

}  // namespace occloop
