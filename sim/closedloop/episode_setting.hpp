#pragma once
// What a closed-loop episode drives through, whatever moves the traffic and builds the
// observations: its name and seed (the observations' scene token), how long it lasts, the ego's
// route, and what the metrics check against: a synthetic world's exact static objects and ground,
// a SUMO net's lanes for the driving direction, or a log's map expansion for the drivable area.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "core/formats/nuscenes/map_expansion.hpp"
#include "sim/closedloop/scenario.hpp"

namespace occloop {

class RouteLanes;

struct EpisodeSetting {
  std::string name;
  std::uint64_t seed = 0;
  double duration_s = 0.0;
  std::vector<Eigen::Vector2d> route_centreline;  // world frame
  double route_start_m = 0.0;   // the ego's start along the centreline
  double route_length_m = 0.0;  // from there to the route's end
  double speed_limit_mps = INFINITY;
  // Crossings that wait for the ego (walkers of `world`).
  std::vector<BuiltScenario::CrossingTrigger> crossing_triggers;
  const World* world = nullptr;  // exact static objects and ground (null: none, e.g. a real log)
  const SumoNet* net = nullptr;  // lanes for the driving direction (null: not measured)
  std::set<std::string> route_lane_ids;  // the net's lanes the route uses (SumoNet::routeLaneIds)
  const nuscenes::MapExpansion* map = nullptr;  // the drivable area where there is no world
  // Without a net, the lanes the route uses (a log's: those its ego drove): the driving direction
  // is measured as driving off them (null: not measured).
  const RouteLanes* route_lanes = nullptr;
};

// The setting of a SUMO scenario: its world, net and route.
EpisodeSetting scenarioSetting(const BuiltScenario& scenario);

// Whether a point lies in a set of map expansion polygons (holes excluded), found by their
// bounds: the drivable area (the drivable metric of episodes on logs), lanes (EPDMS's driving
// direction and lane keeping).
class MapRegion {
 public:
  explicit MapRegion(const std::vector<const nuscenes::MapPolygon*>& polygons);
  bool contains(const Eigen::Vector2d& p) const;
  bool empty() const { return polygons_.empty(); }

 private:
  struct Ring {
    std::vector<Eigen::Vector2d> points;
    Eigen::Vector2d min, max;
  };
  std::vector<std::vector<Ring>> polygons_;  // exterior first, then the holes
};

// The map's `drivable_area` polygons (none where it has no such layer).
MapRegion mapDrivableArea(const nuscenes::MapExpansion& map);

// Where a point lies for the driving direction on logs (the closed loop's metric and EPDMS's DDC):
// on the route (in a lane or lane connector that holds a point the logged ego drove, or in a road
// block, the lanes of one direction, that holds one: NAVSIM's route lanes are its route's road
// blocks' lanes), on another lane (off the route: another direction, or a road it did not take),
// or in an intersection: a road segment marked is_intersection, or in no lane, lane connector or
// road block at all (maps without connectors, as the synthetic ones, leave the junctions out).
class RouteLanes {
 public:
  RouteLanes(const nuscenes::MapExpansion& map, const std::vector<Eigen::Vector2d>& driven);
  enum class Where { OnRoute, OffRoute, Intersection };
  Where at(const Eigen::Vector2d& p) const;

 private:
  std::vector<MapRegion> route_, others_;  // lanes, lane connectors and road blocks
  MapRegion intersections_;
};


}  // namespace occloop
