#pragma once
// The map of a town as a nuScenes map expansion: drivable areas (junctions and carriageways),
// lanes, walkways and lane dividers, from the SUMO net and the world built around it. The synthetic
// logs write it; the closed loop rasterizes it around the ego for every observation.

#include "core/formats/nuscenes/map_expansion.hpp"
#include "sim/world/sumo_net.hpp"
#include "sim/world/world.hpp"

namespace occloop {

nuscenes::MapExpansion mapExpansionOf(const SumoNet& net, const World& world);

}  // namespace occloop
