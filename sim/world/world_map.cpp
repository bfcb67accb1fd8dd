#include "sim/world/world_map.hpp"

#include <algorithm>
#include <string>

namespace occloop {

nuscenes::MapExpansion mapExpansionOf(const SumoNet& net, const World& world) {
  nuscenes::MapExpansion m;
  m.version = "1.3";
  int id = 0;
  auto polygonOf = [&](const std::vector<Eigen::Vector2d>& exterior) {
    const std::string token = "polygon-" + std::to_string(id++);
    m.polygons[token] = {token, exterior, {}};
    return token;
  };
  auto strip = [](const std::vector<Eigen::Vector2d>& line, double width) {
    std::vector<Eigen::Vector2d> left, right;
    for (std::size_t k = 0; k < line.size(); ++k) {
      const Eigen::Vector2d d = (k + 1 < line.size() ? line[k + 1] - line[k] : line[k] - line[k - 1]).normalized();
      const Eigen::Vector2d n(-d.y(), d.x());
      left.push_back(line[k] + 0.5 * width * n);
      right.push_back(line[k] - 0.5 * width * n);
    }
    std::reverse(right.begin(), right.end());
    left.insert(left.end(), right.begin(), right.end());
    return left;
  };
  nuscenes::MapRecord drivable{"drivable-area", {}, "", {}, {}};
  for (const auto& j : net.junctions) {
    if (j.shape.size() >= 3) drivable.polygon_tokens.push_back(polygonOf(j.shape));
  }
  for (const auto& e : net.edges) {
    if (!e.isNormal()) continue;
    for (const auto& l : e.lanes) {
      const std::string poly = polygonOf(strip(l.shape, l.width));
      if (l.pedestrian_only) {
        m.layers["walkway"].push_back({"walkway-" + l.id, {poly}, "", {}, {}});
      } else {
        drivable.polygon_tokens.push_back(poly);
        m.layers["lane"].push_back({"lane-" + l.id, {poly}, "", {{"lane_type", "CAR"}},
                                    {{"from_edge_line_token", "null"}, {"to_edge_line_token", "null"},
                                     {"left_lane_divider_segments", "[]"}, {"right_lane_divider_segments", "[]"}}});
      }
    }
  }
  m.layers["drivable_area"].push_back(drivable);
  for (std::size_t k = 0; k < world.lane_dividers.size(); ++k) {
    const std::string line = "line-" + std::to_string(k);
    m.lines[line] = {line, world.lane_dividers[k]};
    m.layers["lane_divider"].push_back({"lane-divider-" + std::to_string(k), {}, line, {}, {{"lane_divider_segments", "[]"}}});
  }
  return m;
}

}  // namespace occloop
