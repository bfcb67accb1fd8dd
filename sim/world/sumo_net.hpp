#pragma once
// A SUMO .net.xml read into plain geometry: edges with their lanes (centre lines, widths,
// permissions) and junction polygons, in the net frame (x east, y north, m).

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace occloop {

struct SumoLane {
  std::string id;
  int index = 0;
  double width = 3.2;  // SUMO's default lane width
  double speed = 13.89;
  std::vector<Eigen::Vector2d> shape;  // centre line
  bool pedestrian_only = false;        // allow="pedestrian": a sidewalk, crossing or walking area
  double length() const;
};

struct SumoEdge {
  std::string id;
  std::string function;  // "" (normal), "internal", "crossing", "walkingarea"
  std::string from, to;
  std::vector<SumoLane> lanes;
  bool isNormal() const { return function.empty() || function == "normal"; }
};

struct SumoJunction {
  std::string id, type;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> shape;
};

struct SumoTrafficLight {
  std::string id;
  int links = 0;  // letters in a state string (the first phase's)
};

struct SumoNet {
  std::vector<SumoEdge> edges;
  std::vector<SumoJunction> junctions;
  std::vector<SumoTrafficLight> traffic_lights;  // the net's tlLogic programmes, one per id
  Eigen::Vector2d min = Eigen::Vector2d::Zero(), max = Eigen::Vector2d::Zero();  // of all shapes

  // Throws std::runtime_error naming the file (and the element) when it cannot be read.
  static SumoNet load(const std::filesystem::path& file);
  const SumoEdge* edge(const std::string& id) const;
  const SumoJunction* junction(const std::string& id) const;
  const SumoTrafficLight* trafficLight(const std::string& id) const;
};

}  // namespace occloop
