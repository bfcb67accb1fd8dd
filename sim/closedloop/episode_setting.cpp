#include "sim/closedloop/episode_setting.hpp"

#include <algorithm>

namespace occloop {

namespace {

double routeSpeedLimit(const BuiltScenario& s) {
  double limit = INFINITY;
  for (const auto& id : s.config.ego.route) {
    double edge = 0;
    for (const auto& l : s.net.edge(id)->lanes) edge = std::max(edge, l.speed);
    limit = std::min(limit, edge);
  }
  return limit;
}

// Even-odd rule on one ring.
bool insideRing(const std::vector<Eigen::Vector2d>& ring, const Eigen::Vector2d& p) {
  bool inside = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Eigen::Vector2d& a = ring[i];
    const Eigen::Vector2d& b = ring[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

}  // namespace

EpisodeSetting scenarioSetting(const BuiltScenario& s) {
  EpisodeSetting e;
  e.name = s.config.name;
  e.seed = s.config.seed;
  e.duration_s = s.config.duration;
  e.route_centreline = s.route_centreline;
  e.route_start_m = s.config.ego.position;
  e.route_length_m = s.route_length;
  e.speed_limit_mps = routeSpeedLimit(s);
  e.crossing_triggers = s.crossing_triggers;
  e.world = &s.world;
  e.net = &s.net;
  e.route_lane_ids = s.net.routeLaneIds(s.config.ego.route);
  e.map = &s.map;
  return e;
}

MapRegion::MapRegion(const std::vector<const nuscenes::MapPolygon*>& polygons) {
  const auto ring = [](const std::vector<Eigen::Vector2d>& pts) {
    Ring r{pts, Eigen::Vector2d::Constant(INFINITY), Eigen::Vector2d::Constant(-INFINITY)};
    for (const auto& p : pts) r.min = r.min.cwiseMin(p), r.max = r.max.cwiseMax(p);
    return r;
  };
  for (const nuscenes::MapPolygon* poly : polygons) {
    if (poly->exterior.size() < 3) continue;
    std::vector<Ring> rings{ring(poly->exterior)};
    for (const auto& h : poly->holes) {
      if (h.size() >= 3) rings.push_back(ring(h));
    }
    polygons_.push_back(std::move(rings));
  }
}

MapRegion mapDrivableArea(const nuscenes::MapExpansion& map) {
  return MapRegion(map.polygonsOf("drivable_area"));
}

bool MapRegion::contains(const Eigen::Vector2d& p) const {
  for (const auto& rings : polygons_) {
    const Ring& ext = rings.front();
    if ((p.array() < ext.min.array()).any() || (p.array() > ext.max.array()).any()) continue;
    if (!insideRing(ext.points, p)) continue;
    bool in_hole = false;
    for (std::size_t h = 1; h < rings.size() && !in_hole; ++h) in_hole = insideRing(rings[h].points, p);
    if (!in_hole) return true;
  }
  return false;
}

RouteLanes::RouteLanes(const nuscenes::MapExpansion& map, const std::vector<Eigen::Vector2d>& driven)
    : intersections_(std::vector<const nuscenes::MapPolygon*>{}) {
  for (const std::string layer : {"lane", "lane_connector", "road_block"}) {
    const auto it = map.layers.find(layer);
    if (it == map.layers.end()) continue;
    for (const auto& record : it->second) {
      MapRegion region(map.polygonsOf(layer, record));
      const bool on_route = std::any_of(driven.begin(), driven.end(), [&](const auto& p) { return region.contains(p); });
      (on_route ? route_ : others_).push_back(std::move(region));
    }
  }
  std::vector<const nuscenes::MapPolygon*> crossings;
  if (const auto it = map.layers.find("road_segment"); it != map.layers.end()) {
    for (const auto& record : it->second) {
      const auto flag = record.json_fields.find("is_intersection");
      if (flag == record.json_fields.end() || flag->second != "true") continue;
      for (const auto* p : map.polygonsOf("road_segment", record)) crossings.push_back(p);
    }
  }
  intersections_ = MapRegion(crossings);
}

RouteLanes::Where RouteLanes::at(const Eigen::Vector2d& p) const {
  if (intersections_.contains(p)) return Where::Intersection;
  const auto in = [&](const std::vector<MapRegion>& regions) {
    return std::any_of(regions.begin(), regions.end(), [&](const MapRegion& r) { return r.contains(p); });
  };
  if (in(route_)) return Where::OnRoute;
  return in(others_) ? Where::OffRoute : Where::Intersection;
}

}  // namespace occloop
