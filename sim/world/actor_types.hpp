#pragma once
// The vehicle types of the synthetic world, one row each: SUMO's vType (its vClass and size), its
// share of random traffic by default, and whether a part of its shape lies outside its body box
// (irregular: a load, a boom). Their shapes are drawn in actor_shapes.cpp; scenarios, the trip
// generator, the scenario pictures and the synthetic logs read this table.

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace occloop {

struct ActorType {
  const char* name;    // the SUMO vType id
  const char* vclass;  // SUMO's vClass
  double length, width, height;  // m
  double traffic_share;          // of the default random-traffic mix
  bool irregular;
};

const std::vector<ActorType>& actorTypes();
const ActorType* findActorType(std::string_view name);  // null for a type not in the table
// The default random-traffic mix (type -> share).
std::map<std::string, double> defaultVehicleMix();

}  // namespace occloop
