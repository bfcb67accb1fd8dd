#pragma once
// Class-appropriate 3-D shapes of SUMO actors, including irregular vehicles whose parts stick out
// of the body: trucks with pipes past the rear, construction vehicles with a lowered boom ahead,
// trailers with an overhanging load. Every actor has an exact shape (a union of parts) and an
// annotation box chosen by policy: `body` (the vehicle body, what a detector outputs; default) or
// `full_extent` (around every part). SUMO's vType length and width cover the full extent, so
// traffic keeps its distance from the protrusions.

#include <string>
#include <string_view>
#include <vector>

#include "sim/traffic/traffic_sim.hpp"
#include "sim/world/world.hpp"

namespace occloop {

enum class AnnotationPolicy { Body, FullExtent };
AnnotationPolicy annotationPolicyFromString(std::string_view name);  // "body" | "full_extent"

struct ActorShape {
  std::string id;
  std::string category;  // nuScenes category of the annotation
  std::vector<WorldPart> parts;  // world frame
  Box3D body;                    // world frame
  Box3D full_extent;             // world frame
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // world frame
  bool irregular = false;        // some part lies outside the body box
  Box3D annotation(AnnotationPolicy policy) const { return policy == AnnotationPolicy::Body ? body : full_extent; }
};

// The SUMO vType ids with a dedicated shape (others fall back to their vClass).
const std::vector<std::string>& shapedVehicleTypes();
ActorShape actorShape(const ActorState& actor);

}  // namespace occloop
