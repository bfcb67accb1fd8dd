#pragma once
// The 3-D world the synthetic logs and the closed loop run in: a flat ground whose class comes
// from the SUMO net (driveable surface, sidewalks, other flat, terrain) and static objects built
// around it by a seeded procedural placement (buildings, walls, poles, signs, trees with canopies
// that may overhang the road, construction zones with cones and barriers). Every object is a
// union of oriented boxes with a class; objects of detection classes also carry an annotation box.
// World frame = SUMO net frame (x east, y north, z up; the ground at z = 0).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "core/math/cell_index.hpp"
#include "core/geometry/box.hpp"
#include "sim/world/sumo_net.hpp"

namespace occloop {

struct WorldPart {
  Box3D box;                  // world frame
  std::uint8_t label = 14;    // OpenOcc class
  std::uint8_t lidarseg = 28;  // nuScenes lidarseg category index
  float intensity = 30.f;     // LiDAR return intensity (0-255)
  // Voxelized as a shell of this thickness (m) instead of solid (buildings); 0 = solid.
  float shell = 0.f;
};

struct WorldObject {
  std::string id;
  std::string category;           // nuScenes category name, e.g. "static.manmade", "movable_object.barrier"
  std::vector<WorldPart> parts;
  std::optional<Box3D> annotation;  // for detection classes (barriers, cones, parked cars)
  std::string attribute;            // nuScenes attribute of the annotation, e.g. "vehicle.parked"
};

// Ground classes on a regular raster.
class GroundMap {
 public:
  GroundMap() = default;
  GroundMap(const Eigen::Vector2d& min, const Eigen::Vector2d& max, double resolution, std::uint8_t fill);
  std::uint8_t at(double x, double y) const;  // OpenOcc label; terrain outside the map
  bool isDrivable(double x, double y) const;
  void fillPolygon(const std::vector<Eigen::Vector2d>& polygon, std::uint8_t label);
  // Fills a polyline thickened to `width` (a lane from its centre line).
  void fillStrip(const std::vector<Eigen::Vector2d>& line, double width, std::uint8_t label);
  const Eigen::Vector2d& min() const { return min_; }
  double resolution() const { return res_; }
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  std::vector<std::int64_t> classCounts() const;  // per OpenOcc label

 private:
  Eigen::Vector2d min_ = Eigen::Vector2d::Zero();
  double res_ = 0.2;
  CellIndexer cell_x_{0.0, 0.2}, cell_y_{0.0, 0.2};  // floor((x - min) / res) per axis
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint8_t> labels_;
};

struct WorldParams {
  double ground_resolution = 0.2;  // m
  double margin = 40.0;            // terrain beyond the net's bounds (m)
  // Buildings along both sides of every road, set back from the sidewalk.
  double building_probability = 0.8;
  std::array<double, 2> building_length = {8, 25}, building_depth = {8, 16}, building_height = {4, 18};
  std::array<double, 2> building_gap = {2, 10}, building_setback = {1.5, 5};
  // Trees on the outer edge of sidewalks; canopies reach over the kerb.
  std::array<double, 2> tree_spacing = {7, 14};
  std::array<double, 2> canopy_diameter = {3, 6};
  double tree_probability = 0.7;
  // Street lights (pole + arm over the road) and signs near junctions.
  double pole_spacing = 30;
  double sign_probability = 0.5;
  // Construction zones: a row of cones and barriers closing part of the outer lane.
  double construction_zones_per_km = 4;
  // Parking lots beside the sidewalk: rows of parked cars nose-in to the road.
  double parking_lot_probability = 0.35;  // per candidate lot
  std::array<int, 2> parked_cars = {3, 8};
  double parked_occupancy = 0.75;  // fraction of the bays taken
  // Walkers beside roads that have no sidewalk lane (SUMO persons need sidewalks).
  double walkers_per_km = 20;
  std::uint64_t seed = 1;
  template <class A>
  void visit(A& a) {
    a("ground_resolution", ground_resolution, Domain::closed(0.02, 10));
    a("margin", margin, Domain::closed(0, 10000));
    a("building_probability", building_probability, Domain::fraction());
    a("building_length", building_length, Domain::positive().ordered());
    a("building_depth", building_depth, Domain::positive().ordered());
    a("building_height", building_height, Domain::positive().ordered());
    a("building_gap", building_gap, Domain::nonNegative().ordered());
    a("building_setback", building_setback, Domain::nonNegative().ordered());
    a("tree_spacing", tree_spacing, Domain::closed(0.5, 10000).ordered());
    a("canopy_diameter", canopy_diameter, Domain::positive().ordered());
    a("tree_probability", tree_probability, Domain::fraction());
    a("pole_spacing", pole_spacing, Domain::closed(1, 100000));
    a("sign_probability", sign_probability, Domain::fraction());
    a("construction_zones_per_km", construction_zones_per_km, Domain::closed(0, 100));
    a("parking_lot_probability", parking_lot_probability, Domain::fraction());
    a("parked_cars", parked_cars, Domain::closed(0, 100).ordered());
    a("parked_occupancy", parked_occupancy, Domain::fraction());
    a("walkers_per_km", walkers_per_km, Domain::closed(0, 1000));
    a("seed", seed);
  }
};

// A walker placed by the scenario (for nets without sidewalks, where SUMO has no persons): it
// walks back and forth along a straight stretch beside the road.
struct Walker {
  std::string id;
  Eigen::Vector2d start = Eigen::Vector2d::Zero(), end = Eigen::Vector2d::Zero();
  double speed = 1.3;   // m/s
  double phase = 0.0;   // s
  // A scripted crossing instead: it waits at `start` until `start_time` s, walks to `end` once
  // and stands there.
  bool once = false;
  double start_time = 0.0;  // s
  // Position and heading at time t (s).
  void poseAt(double t, Eigen::Vector2d& position, double& yaw, Eigen::Vector2d& velocity) const;
};

struct World {
  GroundMap ground;
  std::vector<WorldObject> objects;
  std::vector<Walker> walkers;
  std::vector<std::vector<Eigen::Vector2d>> lane_dividers;  // between lanes of one edge
  std::vector<std::vector<Eigen::Vector2d>> road_edges;     // outer borders of the carriageway
};

// The objects of construction zones, standing on the ground at `base` and facing along `dir`: a
// traffic cone (0.4 x 0.4 x 0.7 m) and a barrier (`length` x 0.5 x 1.0 m), each with its
// detection box.
WorldObject trafficCone(const std::string& id, const Eigen::Vector2d& base, const Eigen::Vector2d& dir);
WorldObject constructionBarrier(const std::string& id, const Eigen::Vector2d& base, const Eigen::Vector2d& dir,
                                double length = 2.0);

// Deterministic for a net and params (the placement draws from a generator seeded by params.seed).
// No building, tree, pole or sign stands on driveable ground (what hangs above it may reach over
// a road); construction zones' cones and barriers stand in their lane by design.
World buildWorld(const SumoNet& net, const WorldParams& params);

}  // namespace occloop
