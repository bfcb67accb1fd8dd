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
  // A lane's line moved sideways by `offset` (left positive).
  auto side = [](const std::vector<Eigen::Vector2d>& line, double offset) {
    std::vector<Eigen::Vector2d> out;
    for (std::size_t k = 0; k < line.size(); ++k) {
      const Eigen::Vector2d d = (k + 1 < line.size() ? line[k + 1] - line[k] : line[k] - line[k - 1]).normalized();
      out.push_back(line[k] + offset * Eigen::Vector2d(-d.y(), d.x()));
    }
    return out;
  };
  // The ring between a left and a right boundary drawn in the driving direction.
  auto ring = [](std::vector<Eigen::Vector2d> left, std::vector<Eigen::Vector2d> right) {
    std::reverse(right.begin(), right.end());
    left.insert(left.end(), right.begin(), right.end());
    return left;
  };
  auto strip = [&](const std::vector<Eigen::Vector2d>& line, double width) {
    return ring(side(line, 0.5 * width), side(line, -0.5 * width));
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
  for (const auto& e : net.edges) {  // after the lanes: their polygon tokens stay as they were
    if (!e.isNormal()) continue;
    // The edge's vehicle lanes as one road block (nuScenes: the lanes of one direction), from the
    // right boundary of its rightmost lane (index 0) to the left one of its leftmost.
    const SumoLane* rightmost = nullptr;
    const SumoLane* leftmost = nullptr;
    for (const auto& l : e.lanes) {
      if (l.pedestrian_only || l.shape.size() < 2) continue;
      if (!rightmost || l.index < rightmost->index) rightmost = &l;
      if (!leftmost || l.index > leftmost->index) leftmost = &l;
    }
    if (!rightmost) continue;
    const std::string poly =
        polygonOf(ring(side(leftmost->shape, 0.5 * leftmost->width), side(rightmost->shape, -0.5 * rightmost->width)));
    m.layers["road_block"].push_back(
        {"road-block-" + e.id, {poly}, "", {}, {{"from_edge_line_token", "null"}, {"to_edge_line_token", "null"}}});
  }
  for (std::size_t k = 0; k < world.lane_dividers.size(); ++k) {
    const std::string line = "line-" + std::to_string(k);
    m.lines[line] = {line, world.lane_dividers[k]};
    m.layers["lane_divider"].push_back({"lane-divider-" + std::to_string(k), {}, line, {}, {{"lane_divider_segments", "[]"}}});
  }
  return m;
}

}  // namespace occloop
