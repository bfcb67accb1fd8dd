#include "core/formats/nuscenes/map_expansion.hpp"


#include "core/formats/json_io.hpp"
#include "core/formats/npy.hpp"  // FormatError

namespace occloop::nuscenes {
namespace fs = std::filesystem;

const std::vector<std::string>& mapExpansionLayerNames() {
  static const std::vector<std::string> kLayers = {
      "drivable_area", "road_segment", "road_block",     "lane",           "ped_crossing", "walkway",
      "stop_line",     "carpark_area", "road_divider",   "lane_divider",   "traffic_light", "lane_connector"};
  return kLayers;
}

std::vector<const MapPolygon*> MapExpansion::polygonsOf(const std::string& layer, const MapRecord& record) const {
  std::vector<const MapPolygon*> out;
  for (const auto& t : record.polygon_tokens) {
    auto p = polygons.find(t);
    if (p == polygons.end()) {
      throw FormatError("map expansion: " + layer + " record " + record.token + " names unknown polygon " + t);
    }
    out.push_back(&p->second);
  }
  return out;
}

std::vector<const MapPolygon*> MapExpansion::polygonsOf(const std::string& layer) const {
  std::vector<const MapPolygon*> out;
  auto it = layers.find(layer);
  if (it == layers.end()) return out;
  for (const auto& r : it->second) {
    const auto of_record = polygonsOf(layer, r);
    out.insert(out.end(), of_record.begin(), of_record.end());
  }
  return out;
}

std::vector<const MapLine*> MapExpansion::linesOf(const std::string& layer) const {
  std::vector<const MapLine*> out;
  auto it = layers.find(layer);
  if (it == layers.end()) return out;
  for (const auto& r : it->second) {
    if (r.line_token.empty()) continue;
    auto l = lines.find(r.line_token);
    if (l == lines.end()) {
      throw FormatError("map expansion: " + layer + " record " + r.token + " names unknown line " + r.line_token);
    }
    out.push_back(&l->second);
  }
  return out;
}

MapExpansion readMapExpansion(const fs::path& file) {
  const nlohmann::json j = readJsonFile(file);
  MapExpansion m;
  try {
    m.version = j.value("version", std::string());
    for (const auto& n : j.at("node")) m.nodes[n.at("token")] = {n.at("x").get<double>(), n.at("y").get<double>()};
    auto pointsOf = [&](const nlohmann::json& tokens, const std::string& owner) {
      std::vector<Eigen::Vector2d> pts;
      for (const auto& t : tokens) {
        auto it = m.nodes.find(t.get<std::string>());
        if (it == m.nodes.end()) {
          throw FormatError(file.string() + ": " + owner + " names unknown node " + t.get<std::string>());
        }
        pts.push_back(it->second);
      }
      return pts;
    };
    for (const auto& l : j.at("line")) {
      const std::string token = l.at("token");
      m.lines[token] = {token, pointsOf(l.at("node_tokens"), "line " + token)};
    }
    for (const auto& p : j.at("polygon")) {
      MapPolygon poly;
      poly.token = p.at("token");
      poly.exterior = pointsOf(p.at("exterior_node_tokens"), "polygon " + poly.token);
      if (p.contains("holes")) {
        for (const auto& h : p["holes"]) poly.holes.push_back(pointsOf(h.at("node_tokens"), "polygon " + poly.token));
      }
      m.polygons[poly.token] = std::move(poly);
    }
    for (const auto& layer : mapExpansionLayerNames()) {
      if (!j.contains(layer)) continue;
      auto& records = m.layers[layer];
      for (const auto& r : j[layer]) {
        MapRecord rec;
        rec.token = r.at("token");
        for (const auto& [k, v] : r.items()) {
          if (k == "token") continue;
          if (k == "polygon_token" && v.is_string()) {
            rec.polygon_tokens.push_back(v);
          } else if (k == "polygon_tokens" && v.is_array()) {
            for (const auto& t : v) rec.polygon_tokens.push_back(t);
          } else if (k == "line_token" && v.is_string()) {
            rec.line_token = v;
          } else if (v.is_string()) {
            rec.fields[k] = v.get<std::string>();
          } else {
            rec.json_fields[k] = v.dump();
          }
        }
        records.push_back(std::move(rec));
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(file.string() + ": malformed map expansion: " + e.what());
  }
  return m;
}

void writeMapExpansion(const fs::path& file, const MapExpansion& m) {
  nlohmann::ordered_json j;
  j["version"] = m.version.empty() ? "1.3" : m.version;
  j["polygon"] = nlohmann::ordered_json::array();
  j["line"] = nlohmann::ordered_json::array();
  j["node"] = nlohmann::ordered_json::array();
  // Nodes are written per primitive (one node per point), as the devkit's primitives allow.
  std::size_t node_id = 0;
  auto addNodes = [&](const std::vector<Eigen::Vector2d>& pts, const std::string& owner) {
    nlohmann::ordered_json tokens = nlohmann::ordered_json::array();
    for (const auto& p : pts) {
      const std::string t = owner + "_n" + std::to_string(node_id++);
      j["node"].push_back({{"token", t}, {"x", p.x()}, {"y", p.y()}});
      tokens.push_back(t);
    }
    return tokens;
  };
  for (const auto& [token, poly] : m.polygons) {
    nlohmann::ordered_json holes = nlohmann::ordered_json::array();
    for (const auto& h : poly.holes) holes.push_back({{"node_tokens", addNodes(h, token)}});
    j["polygon"].push_back({{"token", token}, {"exterior_node_tokens", addNodes(poly.exterior, token)}, {"holes", holes}});
  }
  for (const auto& [token, line] : m.lines) j["line"].push_back({{"token", token}, {"node_tokens", addNodes(line.points, token)}});
  for (const auto& layer : mapExpansionLayerNames()) {
    nlohmann::ordered_json records = nlohmann::ordered_json::array();
    if (auto it = m.layers.find(layer); it != m.layers.end()) {
      for (const auto& r : it->second) {
        nlohmann::ordered_json rec = {{"token", r.token}};
        if (layer == "drivable_area") {
          rec["polygon_tokens"] = r.polygon_tokens;
        } else if (!r.polygon_tokens.empty()) {
          rec["polygon_token"] = r.polygon_tokens.front();
        }
        if (!r.line_token.empty()) rec["line_token"] = r.line_token;
        for (const auto& [k, v] : r.fields) rec[k] = v;
        for (const auto& [k, v] : r.json_fields) rec[k] = nlohmann::ordered_json::parse(v);
        records.push_back(rec);
      }
    }
    j[layer] = records;
  }
  j["arcline_path_3"] = nlohmann::ordered_json::object();
  j["connectivity"] = nlohmann::ordered_json::object();
  writeJsonFile(file, j);
}

}  // namespace occloop::nuscenes
