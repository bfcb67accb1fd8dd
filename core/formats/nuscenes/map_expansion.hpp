#pragma once
// The nuScenes map expansion (optional): `maps/expansion/<location>.json` with node, line and
// polygon primitives and the semantic layers that refer to them (reference.md section 2).

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace occloop::nuscenes {

struct MapPolygon {
  std::string token;
  std::vector<Eigen::Vector2d> exterior;
  std::vector<std::vector<Eigen::Vector2d>> holes;
};

struct MapLine {
  std::string token;
  std::vector<Eigen::Vector2d> points;
};

// One record of a layer: its token, the polygons or line it is drawn with, and its other scalar
// fields (e.g. a lane's lane_type).
struct MapRecord {
  std::string token;
  std::vector<std::string> polygon_tokens;  // "polygon_token", or "polygon_tokens" (drivable_area)
  std::string line_token;
  std::map<std::string, std::string> fields;       // string fields
  std::map<std::string, std::string> json_fields;  // other fields, as JSON text
};

struct MapExpansion {
  std::string version;
  std::map<std::string, Eigen::Vector2d> nodes;
  std::map<std::string, MapLine> lines;
  std::map<std::string, MapPolygon> polygons;
  std::map<std::string, std::vector<MapRecord>> layers;  // layer name -> records

  // Geometry of a layer's records; unknown tokens throw FormatError naming layer and record.
  std::vector<const MapPolygon*> polygonsOf(const std::string& layer) const;
  // The polygons of one record of `layer` (the layer named in the error).
  std::vector<const MapPolygon*> polygonsOf(const std::string& layer, const MapRecord& record) const;
  std::vector<const MapLine*> linesOf(const std::string& layer) const;
};

// The layers the devkit knows (reference.md section 2).
const std::vector<std::string>& mapExpansionLayerNames();

MapExpansion readMapExpansion(const std::filesystem::path& file);
void writeMapExpansion(const std::filesystem::path& file, const MapExpansion& map);

}  // namespace occloop::nuscenes
