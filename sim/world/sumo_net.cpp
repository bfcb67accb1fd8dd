#include "sim/world/sumo_net.hpp"

#include <pugixml.hpp>

#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace occloop {
namespace {
std::vector<Eigen::Vector2d> parseShape(const std::string& text, const std::string& where) {
  std::vector<Eigen::Vector2d> pts;
  std::istringstream in(text);
  std::string pair;
  while (in >> pair) {
    const auto comma = pair.find(',');
    if (comma == std::string::npos) throw std::runtime_error(where + ": malformed shape point '" + pair + "'");
    try {
      pts.emplace_back(std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1)));
    } catch (const std::exception&) {
      throw std::runtime_error(where + ": malformed shape point '" + pair + "'");
    }
  }
  return pts;
}
}  // namespace

double SumoLane::length() const {
  double l = 0;
  for (std::size_t i = 1; i < shape.size(); ++i) l += (shape[i] - shape[i - 1]).norm();
  return l;
}

SumoNet SumoNet::load(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw std::runtime_error("SUMO net not found: " + file.string());
  pugi::xml_document doc;
  const pugi::xml_parse_result res = doc.load_file(file.c_str());
  if (!res) {
    throw std::runtime_error(file.string() + ": not a readable SUMO net (" + res.description() + " at byte " +
                             std::to_string(res.offset) + ")");
  }
  const pugi::xml_node root = doc.child("net");
  if (!root) throw std::runtime_error(file.string() + ": no <net> element");
  SumoNet net;
  net.min = Eigen::Vector2d::Constant(1e30);
  net.max = Eigen::Vector2d::Constant(-1e30);
  auto grow = [&](const std::vector<Eigen::Vector2d>& pts) {
    for (const auto& p : pts) {
      net.min = net.min.cwiseMin(p);
      net.max = net.max.cwiseMax(p);
    }
  };
  for (const pugi::xml_node e : root.children("edge")) {
    SumoEdge edge;
    edge.id = e.attribute("id").as_string();
    edge.function = e.attribute("function").as_string();
    edge.from = e.attribute("from").as_string();
    edge.to = e.attribute("to").as_string();
    for (const pugi::xml_node l : e.children("lane")) {
      SumoLane lane;
      lane.id = l.attribute("id").as_string();
      lane.index = l.attribute("index").as_int();
      lane.width = l.attribute("width").as_double(3.2);
      lane.speed = l.attribute("speed").as_double(13.89);
      lane.pedestrian_only = std::string(l.attribute("allow").as_string()) == "pedestrian";
      lane.shape = parseShape(l.attribute("shape").as_string(), file.string() + ": lane " + lane.id);
      if (lane.shape.size() < 2) throw std::runtime_error(file.string() + ": lane " + lane.id + " has no shape");
      grow(lane.shape);
      edge.lanes.push_back(std::move(lane));
    }
    net.edges.push_back(std::move(edge));
  }
  for (const pugi::xml_node j : root.children("junction")) {
    SumoJunction junction;
    junction.id = j.attribute("id").as_string();
    junction.type = j.attribute("type").as_string();
    junction.position = {j.attribute("x").as_double(), j.attribute("y").as_double()};
    junction.shape = parseShape(j.attribute("shape").as_string(), file.string() + ": junction " + junction.id);
    grow(junction.shape);
    net.junctions.push_back(std::move(junction));
  }
  for (const pugi::xml_node c : root.children("connection")) {
    net.connections.push_back({c.attribute("from").as_string(), c.attribute("to").as_string(), c.attribute("via").as_string(),
                               c.attribute("fromLane").as_int(), c.attribute("toLane").as_int()});
  }
  for (const pugi::xml_node t : root.children("tlLogic")) {
    const std::string id = t.attribute("id").as_string();
    if (net.trafficLight(id)) continue;  // a second programme of the same light
    net.traffic_lights.push_back({id, static_cast<int>(std::string(t.child("phase").attribute("state").as_string()).size())});
  }
  if (net.edges.empty()) throw std::runtime_error(file.string() + ": the net has no edges");
  return net;
}

const SumoEdge* SumoNet::edge(const std::string& id) const {
  for (const auto& e : edges) {
    if (e.id == id) return &e;
  }
  return nullptr;
}

const SumoJunction* SumoNet::junction(const std::string& id) const {
  for (const auto& j : junctions) {
    if (j.id == id) return &j;
  }
  return nullptr;
}

std::set<std::string> SumoNet::routeLaneIds(const std::vector<std::string>& route) const {
  std::set<std::string> ids;
  for (const auto& id : route) {
    if (const SumoEdge* e = edge(id)) {
      for (const auto& l : e->lanes) ids.insert(l.id);
    }
  }
  for (std::size_t i = 0; i + 1 < route.size(); ++i) {
    std::vector<std::string> frontier;  // internal lanes on the way from route[i] to route[i + 1]
    for (const auto& c : connections) {
      if (c.from == route[i] && c.to == route[i + 1] && !c.via.empty()) frontier.push_back(c.via);
    }
    while (!frontier.empty()) {
      const std::string via = frontier.back();
      frontier.pop_back();
      if (!ids.insert(via).second) continue;
      const std::string internal_edge = via.substr(0, via.rfind('_'));
      for (const auto& c : connections) {
        if (c.from == internal_edge && c.to == route[i + 1] && !c.via.empty()) frontier.push_back(c.via);
      }
    }
  }
  return ids;
}

namespace {

// The edge of an internal lane's id and the lane's index (":B1_0_1" -> ":B1_0", 1).
std::pair<std::string, int> edgeAndIndexOf(const std::string& lane_id) {
  const auto cut = lane_id.rfind('_');
  if (cut == std::string::npos) return {lane_id, 0};
  return {lane_id.substr(0, cut), std::atoi(lane_id.c_str() + cut + 1)};
}

const SumoLane* laneOf(const SumoEdge* e, const std::string& lane_id) {
  if (!e) return nullptr;
  for (const auto& l : e->lanes) {
    if (l.id == lane_id) return &l;
  }
  return nullptr;
}

// A connector is a lane or two (a junction split where left turns wait); more means a cycle.
constexpr std::size_t kMaxConnectorLanes = 8;

}  // namespace

std::vector<const SumoLane*> SumoNet::connectorLanes(const std::string& from, int from_lane, const std::string& to,
                                                     int to_lane) const {
  const SumoConnection* first = nullptr;
  for (const auto& c : connections) {
    if (c.from != from || c.to != to || c.from_lane != from_lane || c.via.empty()) continue;
    if (!first || c.to_lane == to_lane) first = &c;
    if (c.to_lane == to_lane) break;
  }
  std::vector<const SumoLane*> out;
  for (std::string via = first ? first->via : ""; !via.empty() && out.size() < kMaxConnectorLanes;) {
    const auto [internal, index] = edgeAndIndexOf(via);
    const SumoLane* lane = laneOf(edge(internal), via);
    if (!lane) break;
    out.push_back(lane);
    via.clear();
    for (const auto& c : connections) {  // a junction split into parts chains its internal lanes
      if (c.from == internal && c.from_lane == index && c.to == to && !c.via.empty()) via = c.via;
    }
  }
  return out;
}

const SumoTrafficLight* SumoNet::trafficLight(const std::string& id) const {
  for (const auto& t : traffic_lights) {
    if (t.id == id) return &t;
  }
  return nullptr;
}

}  // namespace occloop
