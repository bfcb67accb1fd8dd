#pragma once
// A SUMO .net.xml read into plain geometry: edges with their lanes (centre lines, widths,
// permissions) and junction polygons, in the net frame (x east, y north, m).

#include <Eigen/Core>
#include <filesystem>
#include <set>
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

// A connection from a lane of one edge to a lane of the next, through a junction's internal lane
// (`via`, empty where the connection has none); internal lanes chain by connections from their
// internal edge.
struct SumoConnection {
  std::string from, to, via;
  int from_lane = 0, to_lane = 0;
};

struct SumoNet {
  std::vector<SumoEdge> edges;
  std::vector<SumoConnection> connections;
  std::vector<SumoJunction> junctions;
  std::vector<SumoTrafficLight> traffic_lights;  // the net's tlLogic programmes, one per id
  Eigen::Vector2d min = Eigen::Vector2d::Zero(), max = Eigen::Vector2d::Zero();  // of all shapes

  // Throws std::runtime_error naming the file (and the element) when it cannot be read.
  static SumoNet load(const std::filesystem::path& file);
  const SumoEdge* edge(const std::string& id) const;
  const SumoJunction* junction(const std::string& id) const;
  const SumoTrafficLight* trafficLight(const std::string& id) const;
  // The lanes a route of edges uses: every lane of its edges and the junctions' internal lanes of
  // the connections between consecutive edges (nuPlan's route lanes and lane connectors).
  std::set<std::string> routeLaneIds(const std::vector<std::string>& route) const;
  // The internal lanes, in driving order, by which lane `from_lane` of edge `from` reaches edge
  // `to` (a junction's lane connector; the one that ends on lane `to_lane` where there are
  // several). Empty where that lane has no connection to `to` through the junction.
  std::vector<const SumoLane*> connectorLanes(const std::string& from, int from_lane, const std::string& to,
                                              int to_lane) const;
};

}  // namespace occloop
