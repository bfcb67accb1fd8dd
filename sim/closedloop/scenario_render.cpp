#include "sim/closedloop/scenario_render.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "core/geometry/polyline.hpp"
#include "core/image/canvas.hpp"
#include "core/vehicle/vehicle_params.hpp"
#include "core/viz/bev_render.hpp"
#include "sim/closedloop/episode_bev.hpp"
#include "sim/world/actor_types.hpp"

namespace occloop {
namespace {

constexpr double kMarginM = 30.0;
constexpr int kMaxSidePx = 1000, kHeaderPx = 56;

struct Pose {
  Eigen::Vector2d xy;
  double heading = 0;
};

// The world -> pixel map of the picture (north up), fitted to the given points.
struct MapView {
  Eigen::Vector2d lo, hi;
  double ppm = 1;
  explicit MapView(const std::vector<Eigen::Vector2d>& points) {
    lo = hi = points.front();
    for (const auto& p : points) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    lo.array() -= kMarginM;
    hi.array() += kMarginM;
    ppm = kMaxSidePx / std::max(hi.x() - lo.x(), hi.y() - lo.y());
  }
  int width() const { return static_cast<int>(std::ceil((hi.x() - lo.x()) * ppm)); }
  int height() const { return static_cast<int>(std::ceil((hi.y() - lo.y()) * ppm)) + kHeaderPx; }
  Eigen::Vector2d operator()(const Eigen::Vector2d& p) const { return {(p.x() - lo.x()) * ppm, (hi.y() - p.y()) * ppm + kHeaderPx}; }
};

Pose lanePose(const SumoNet& net, const std::string& edge, int lane, double position) {
  for (const auto& l : net.edge(edge)->lanes) {
    if (l.index == lane) {
      const PolylinePoint p = pointAtArcLength(l.shape, position);
      return {p.xy, p.heading};
    }
  }
  return {};
}

std::vector<Eigen::Vector2d> rectangle(const Pose& p, double length, double width, const MapView& view) {
  const Eigen::Vector2d f(std::cos(p.heading), std::sin(p.heading)), l(-f.y(), f.x());
  std::vector<Eigen::Vector2d> out;
  for (const auto& [a, b] : {std::pair{0.5, 0.5}, {0.5, -0.5}, {-0.5, -0.5}, {-0.5, 0.5}}) {
    out.push_back(view(p.xy + a * length * f + b * width * l));
  }
  return out;
}

struct ActorMark {
  std::string id, type;
  Pose pose;
};

std::vector<ActorMark> actorMarks(const BuiltScenario& s) {
  std::vector<ActorMark> out;
  for (const auto& a : s.config.actors) {
    ActorMark m{a.id, a.type, lanePose(s.net, a.edge, a.lane, a.position)};
    for (const auto& p : s.parked) {
      if (p.id == a.id) m.pose = {p.center, p.yaw};
    }
    out.push_back(m);
  }
  return out;
}

void drawRoads(Canvas& canvas, const EpisodeRoads& roads, const MapView& view) {
  const Rgb road = {205, 205, 205};
  for (const auto& j : roads.junctions) {
    std::vector<Eigen::Vector2d> px;
    for (const auto& p : j) px.push_back(view(p));
    if (px.size() >= 3) canvas.fillPolygon(px, road);
  }
  for (const auto& l : roads.lanes) {
    std::vector<Eigen::Vector2d> px;
    for (const auto& p : l.centre) px.push_back(view(p));
    canvas.polyline(px, road, std::max(1.0, l.width * view.ppm));
  }
}

void drawHeader(Canvas& canvas, const ScenarioConfig& c, const MapView& view) {
  canvas.fillRect(0, 0, canvas.width(), kHeaderPx, {255, 255, 255});
  canvas.text(8, 20, fmt::format("{}  (seed {}, {} s, {}; tags: {})", c.name, c.seed, c.duration, c.mode, fmt::join(c.tags, ", ")),
              {20, 20, 20}, 14, true);
  canvas.text(8, 42, c.description.empty() ? "(no description)" : c.description, {60, 60, 60}, 12);
  const double bar_m = std::pow(10.0, std::floor(std::log10(std::max(1.0, 100.0 / view.ppm * 1.0))));
  const double x0 = 8, y0 = canvas.height() - 12.0;
  canvas.line({x0, y0}, {x0 + bar_m * view.ppm, y0}, {20, 20, 20}, 3);
  canvas.text(x0, y0 - 6, fmt::format("{:g} m", bar_m), {20, 20, 20}, 11);
}

// Cones and barriers (orange), the lanes closed for SUMO's drivers (a red outline), where actors
// stop at a position (a dark red bar), and the mid-block crossings (a line from where the pedestrian waits, with its start time).
void drawStatic(Canvas& canvas, const BuiltScenario& s, const MapView& view) {
  for (const auto& o : s.world.objects) {
    if (!o.annotation || (o.category != "movable_object.trafficcone" && o.category != "movable_object.barrier")) continue;
    const Box3D& b = *o.annotation;
    canvas.fillPolygon(rectangle({b.center.head<2>(), b.yaw()}, b.size.x(), b.size.y(), view), {240, 130, 20});
  }
  for (const auto& st : s.stand_ins) {
    const Pose front = lanePose(s.net, st.edge, st.lane, st.front);
    const Pose mid = lanePose(s.net, st.edge, st.lane, st.front - 0.5 * st.length);
    canvas.polyline(rectangle(mid, st.length, st.width, view), {200, 30, 30}, 1.5, true);
    const Eigen::Vector2d at = view(front.xy);
    canvas.text(at.x() + 6, at.y() + 14, st.id + ": lane closed for SUMO", {200, 30, 30}, 11);
  }
  for (const auto& a : s.config.actors) {  // "stop at s": a bar across the lane where its front stops
    if (!a.stop_position) continue;
    const Pose at = lanePose(s.net, a.stopEdge(), a.lane_change ? a.lane_change->lane : a.lane, *a.stop_position);
    canvas.fillPolygon(rectangle(at, 0.8, 3.0, view), {150, 20, 20});
    const Eigen::Vector2d px = view(at.xy);
    canvas.text(px.x() + 6, px.y() + 14, a.id + " stops here", {150, 20, 20}, 11);
  }
  for (const auto& p : s.config.pedestrians) {
    for (const auto& w : s.world.walkers) {
      if (w.id != p.id) continue;
      canvas.line(view(w.start), view(w.end), {170, 40, 170}, 2);
      canvas.circle(view(w.start), 4, {170, 40, 170});
      const Eigen::Vector2d at = view(w.start);
      const std::string when = p.start_time ? fmt::format("at {:g} s", *p.start_time)
                                            : fmt::format("when the ego is {:g} m away", *p.start_distance);
      canvas.text(at.x() + 6, at.y() + 4, fmt::format("{} (crosses {})", p.id, when), {170, 40, 170}, 11);
    }
  }
}

}  // namespace

ImageRGB renderScenario(const BuiltScenario& s) {
  const std::vector<ActorMark> actors = actorMarks(s);
  std::vector<Eigen::Vector2d> extent = s.route_centreline;
  for (const auto& a : actors) extent.push_back(a.pose.xy);
  if (extent.empty()) extent.push_back(Eigen::Vector2d::Zero());
  const MapView view(extent);
  Canvas canvas(view.width(), view.height(), {245, 245, 240});
  drawRoads(canvas, roadsOf(s.net), view);
  for (const auto& tl : s.config.traffic_lights) {
    for (const auto& j : s.net.junctions) {
      if (j.id == tl.id) canvas.circle(view(j.position), 7, {220, 40, 40});
    }
  }
  drawStatic(canvas, s, view);
  std::vector<Eigen::Vector2d> route;
  for (const auto& p : s.route_centreline) route.push_back(view(p));
  canvas.polyline(route, {40, 90, 220}, 3, false, 0.8);
  const ScenarioEgo& e = s.config.ego;
  const VehicleParams& ego = egoVehicle();
  canvas.fillPolygon(rectangle(lanePose(s.net, e.route.front(), e.lane, e.position), ego.length, ego.width, view), {40, 90, 220});
  const auto& dims = vehicleTypeDims();
  for (const auto& a : actors) {
    const auto it = dims.find(a.type);
    const double length = it == dims.end() ? 4.6 : it->second.length, width = it == dims.end() ? 1.9 : it->second.width;
    const ActorType* type = findActorType(a.type);
    const bool irregular = type && type->irregular;
    const auto box = rectangle(a.pose, length, width, view);
    canvas.fillPolygon(box, {90, 90, 90}, 0.8);
    canvas.polyline(box, irregular ? Rgb{230, 120, 0} : Rgb{30, 30, 30}, irregular ? 2.5 : 1.0, true);
    const Eigen::Vector2d at = view(a.pose.xy);
    canvas.text(at.x() + 6, at.y() - 6, a.id + " (" + a.type + ")", {20, 20, 20}, 11);
  }
  drawHeader(canvas, s.config, view);
  return canvas.toImage();
}

}  // namespace occloop
