#include "sim/closedloop/scenario.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>

#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "core/geometry/polyline.hpp"
#include "sim/world/actor_shapes.hpp"
#include "sim/world/world_map.hpp"

namespace occloop {
namespace fs = std::filesystem;

namespace {

[[noreturn]] void fail(const fs::path& file, const std::string& key, const std::string& what) {
  scenarioKeyError(file, key, what);
}

const SumoEdge& edgeOf(const SumoNet& net, const std::string& id, const fs::path& file, const std::string& key) {
  const SumoEdge* e = net.edge(id);
  if (!e || !e->isNormal()) fail(file, key, "no edge '" + id + "' in the net");
  return *e;
}

const SumoLane& laneOf(const SumoEdge& e, int index, const fs::path& file, const std::string& key) {
  for (const auto& l : e.lanes) {
    if (l.index == index) return l;
  }
  fail(file, key, fmt::format("edge '{}' has no lane {} (it has {})", e.id, index, e.lanes.size()));
}

void checkPosition(const SumoLane& lane, double position, const fs::path& file, const std::string& key) {
  if (!(position >= 0 && position <= lane.length())) {
    fail(file, key, fmt::format("position {} is not on lane '{}' (0 .. {:.1f} m)", position, lane.id, lane.length()));
  }
}

// "Stop at s": on the departure edge ahead of the departure position, or on an edge of the route;
// on the lane the actor drives there (after its scripted lane change, if it has one).
void checkStopPosition(const ScenarioActor& a, const std::string& key, const SumoNet& net, const fs::path& file) {
  if (a.stop_at) fail(file, key + ".stop_position", "give one of 'stop_at' (s) and 'stop_position' (m), not both");
  if (a.parked()) fail(file, key + ".stop_position", "a parked actor (lateral or heading offset) stands still anyway");
  const std::string& edge = a.stopEdge();
  const bool on_route = edge == a.edge || std::find(a.route.begin(), a.route.end(), edge) != a.route.end();
  if (!on_route) fail(file, key + ".stop_edge", "'" + edge + "' is neither the departure edge nor on the actor's route");
  const int lane = a.lane_change ? a.lane_change->lane : a.lane;
  checkPosition(laneOf(edgeOf(net, edge, file, key + ".stop_edge"), lane, file, key + ".lane"), *a.stop_position, file,
                key + ".stop_position");
  if (edge == a.edge && !(*a.stop_position > a.position)) {
    fail(file, key + ".stop_position", fmt::format("{} (allowed: ahead of the departure position {})", *a.stop_position, a.position));
  }
}

void checkActor(const ScenarioActor& a, const std::string& key, const SumoNet& net, const fs::path& file,
                std::set<std::string>& ids) {
  if (!ids.insert(a.id).second || a.id == "ego" || a.id.rfind(kStandInTypePrefix, 0) == 0) {
    fail(file, key + ".id", "'" + a.id + "' is taken (\"ego\" and names starting with " + std::string(kStandInTypePrefix) +
                                " are the loop's own)");
  }
  const SumoEdge& e = edgeOf(net, a.edge, file, key + ".edge");
  checkPosition(laneOf(e, a.lane, file, key + ".lane"), a.position, file, key + ".position");
  if (a.lane_change) {
    laneOf(e, a.lane_change->lane, file, key + ".lane_change.lane");
    if (!(a.lane_change->at >= 0) || !(a.lane_change->duration > 0)) {
      fail(file, key + ".lane_change", "'at' must be >= 0 and 'duration' positive");
    }
  }
  for (std::size_t k = 0; k < a.route.size(); ++k) edgeOf(net, a.route[k], file, fmt::format("{}.route[{}]", key, k));
  if (a.stop_position) checkStopPosition(a, key, net, file);
  const auto& types = shapedVehicleTypes();
  if (std::find(types.begin(), types.end(), a.type) == types.end()) {
    fail(file, key + ".type", fmt::format("unknown vehicle type '{}' (known: {})", a.type, fmt::join(types, ", ")));
  }
}

// A stretch of a lane (a zone's, a closure's): a free id, a vehicle lane of the net, from < to on it.
const SumoLane& checkStretch(const std::string& id, const std::string& edge, int lane_index, double from, double to,
                             const std::string& key, const SumoNet& net, const fs::path& file, std::set<std::string>& ids) {
  if (!ids.insert(id).second) fail(file, key + ".id", "'" + id + "' is taken");
  const SumoLane& lane = laneOf(edgeOf(net, edge, file, key + ".edge"), lane_index, file, key + ".lane");
  if (lane.pedestrian_only) fail(file, key + ".lane", "lane '" + lane.id + "' is a sidewalk");
  checkPosition(lane, from, file, key + ".from");
  checkPosition(lane, to, file, key + ".to");
  if (!(to > from)) fail(file, key + ".to", fmt::format("{} (allowed: > from = {})", to, from));
  return lane;
}

void checkZone(const ConstructionZone& z, const std::string& key, const SumoNet& net, const fs::path& file,
               std::set<std::string>& ids) {
  const SumoLane& lane = checkStretch(z.id, z.edge, z.lane, z.from, z.to, key, net, file, ids);
  if (!(z.width >= 0 && z.width <= lane.width)) {
    fail(file, key + ".width", fmt::format("{} (allowed: 0 .. the lane's width {:.2f} m; 0: all of it)", z.width, lane.width));
  }
  if (!(z.taper >= 0 && std::isfinite(z.taper))) fail(file, key + ".taper", fmt::format("{} (allowed: >= 0)", z.taper));
}

void checkPedestrian(const CrossingPedestrian& p, const std::string& key, const SumoNet& net, const fs::path& file,
                     std::set<std::string>& ids) {
  if (!ids.insert(p.id).second || p.id == "ego") fail(file, key + ".id", "'" + p.id + "' is taken");
  const SumoEdge& e = edgeOf(net, p.edge, file, key + ".edge");
  const auto lane = std::find_if(e.lanes.begin(), e.lanes.end(), [](const SumoLane& l) { return !l.pedestrian_only; });
  if (lane == e.lanes.end()) fail(file, key + ".edge", "edge '" + e.id + "' has no vehicle lane to cross");
  checkPosition(*lane, p.position, file, key + ".position");
  if (!(p.speed > 0 && p.speed <= 10)) fail(file, key + ".speed", fmt::format("{} (allowed: (0, 10] m/s)", p.speed));
  if (p.start_time.has_value() == p.start_distance.has_value()) {
    fail(file, key, "give one of 'start_time' (s) and 'start_distance' (m from the ego's front)");
  }
  if (p.start_time && !(*p.start_time >= 0 && std::isfinite(*p.start_time))) {
    fail(file, key + ".start_time", fmt::format("{} (allowed: >= 0)", *p.start_time));
  }
  if (p.start_distance && !(*p.start_distance >= 0 && std::isfinite(*p.start_distance))) {
    fail(file, key + ".start_distance", fmt::format("{} (allowed: >= 0)", *p.start_distance));
  }
  if (!(p.kerb_offset >= 0 && p.kerb_offset <= 10)) {
    fail(file, key + ".kerb_offset", fmt::format("{} (allowed: 0 .. 10 m)", p.kerb_offset));
  }
}

void checkNames(const ScenarioConfig& c, const SumoNet& net, const fs::path& file) {
  if (c.ego.route.empty()) fail(file, "ego.route", "empty");
  for (std::size_t i = 0; i < c.ego.route.size(); ++i) edgeOf(net, c.ego.route[i], file, fmt::format("ego.route[{}]", i));
  const SumoLane& start = laneOf(edgeOf(net, c.ego.route[0], file, "ego.route[0]"), c.ego.lane, file, "ego.lane");
  if (start.pedestrian_only) fail(file, "ego.lane", "lane '" + start.id + "' is a sidewalk");
  checkPosition(start, c.ego.position, file, "ego.position");
  std::set<std::string> ids, zones;
  for (std::size_t i = 0; i < c.actors.size(); ++i) checkActor(c.actors[i], fmt::format("actors[{}]", i), net, file, ids);
  for (std::size_t i = 0; i < c.static_objects.parked.size(); ++i) {
    checkActor(c.static_objects.parked[i].actor(), fmt::format("static.parked[{}]", i), net, file, ids);
  }
  for (std::size_t i = 0; i < c.static_objects.construction_zones.size(); ++i) {
    checkZone(c.static_objects.construction_zones[i], fmt::format("static.construction_zones[{}]", i), net, file, zones);
  }
  for (std::size_t i = 0; i < c.static_objects.lane_closures.size(); ++i) {
    const LaneClosure& z = c.static_objects.lane_closures[i];
    checkStretch(z.id, z.edge, z.lane, z.from, z.to, fmt::format("static.lane_closures[{}]", i), net, file, zones);
  }
  for (std::size_t i = 0; i < c.pedestrians.size(); ++i) {
    const CrossingPedestrian& p = c.pedestrians[i];
    const std::string key = fmt::format("pedestrians[{}]", i);
    checkPedestrian(p, key, net, file, ids);
    if (p.start_distance && std::find(c.ego.route.begin(), c.ego.route.end(), p.edge) == c.ego.route.end()) {
      fail(file, key + ".edge", "'" + p.edge + "': a crossing that waits for the ego (start_distance) must be on the ego's route");
    }
  }
}

// The lane of an edge the ego drives: the scenario's lane index where the edge has it, else its
// first vehicle lane (nullptr where it has none).
const SumoLane* egoLane(const SumoEdge& e, int lane_index) {
  const SumoLane* chosen = nullptr;
  for (const auto& l : e.lanes) {
    if (!l.pedestrian_only && (!chosen || l.index == lane_index)) chosen = &l;
  }
  return chosen;
}

// Whether lane `from_lane` of edge `from` has a connection to edge `to` (to lane `to_lane`, or any
// lane where it is negative).
bool connects(const SumoNet& net, const std::string& from, int from_lane, const std::string& to, int to_lane) {
  return std::any_of(net.connections.begin(), net.connections.end(), [&](const SumoConnection& c) {
    return c.from == from && c.from_lane == from_lane && c.to == to && (to_lane < 0 || c.to_lane == to_lane);
  });
}

// The lane the ego drives on each edge of its route, as a lane-level route planner picks them:
// the first edge's is where it starts (the scenario's lane), and each later edge's, chosen from
// the last edge back, is a lane from which the next edge's lane (or else the next edge) is
// reached, the one nearest the scenario's lane index (a left turn from the left-turn lane).
std::vector<const SumoLane*> routeLanes(const ScenarioConfig& c, const SumoNet& net) {
  const auto& route = c.ego.route;
  std::vector<const SumoLane*> lanes(route.size(), nullptr);
  for (std::size_t i = route.size(); i-- > 0;) {
    const SumoEdge& e = *net.edge(route[i]);
    lanes[i] = egoLane(e, c.ego.lane);
    if (i == 0 || i + 1 == route.size() || !lanes[i]) continue;
    const int next = lanes[i + 1] ? lanes[i + 1]->index : -1;
    const auto rank = [&](const SumoLane& l) {  // lower is better; 2 * lanes + 1: no connection
      const int near = std::abs(l.index - c.ego.lane);
      if (connects(net, route[i], l.index, route[i + 1], next)) return near;
      if (connects(net, route[i], l.index, route[i + 1], -1)) return near + static_cast<int>(e.lanes.size());
      return 2 * static_cast<int>(e.lanes.size()) + 1;
    };
    int best = rank(*lanes[i]);
    for (const auto& l : e.lanes) {
      if (l.pedestrian_only) continue;
      const int r = rank(l);
      if (r < best) best = r, lanes[i] = &l;
    }
  }
  return lanes;
}

// The ego's lane along its route: each edge's lane (routeLanes) and, between two edges, the
// junction's connector from the one lane to the next (where the net has none, the line runs
// straight across).
std::vector<Eigen::Vector2d> routeCentreline(const ScenarioConfig& c, const SumoNet& net) {
  std::vector<Eigen::Vector2d> line;
  const auto append = [&](const SumoLane& lane) {
    for (const auto& p : lane.shape) {
      if (line.empty() || (line.back() - p).norm() > 1e-6) line.push_back(p);
    }
  };
  const auto& route = c.ego.route;
  const std::vector<const SumoLane*> lanes = routeLanes(c, net);
  for (std::size_t i = 0; i < route.size(); ++i) {
    if (!lanes[i]) continue;
    append(*lanes[i]);
    if (i + 1 == route.size()) break;
    const int next = lanes[i + 1] ? lanes[i + 1]->index : 0;
    for (const SumoLane* connector : net.connectorLanes(route[i], lanes[i]->index, route[i + 1], next)) append(*connector);
  }
  return line;
}

std::vector<BuiltScenario::ParkedPose> parkedPoses(const ScenarioConfig& c, const SumoNet& net) {
  std::vector<BuiltScenario::ParkedPose> out;
  for (const auto& a : c.actors) {
    if (!a.parked()) continue;
    const SumoEdge& e = *net.edge(a.edge);
    const SumoLane* lane = nullptr;
    for (const auto& l : e.lanes) lane = l.index == a.lane ? &l : lane;
    const PolylinePoint at = pointAtArcLength(lane->shape, a.position);
    const Eigen::Vector2d left(-std::sin(at.heading), std::cos(at.heading));
    out.push_back({a.id, at.xy + a.lateral_offset * left, at.heading + a.heading_offset_deg * M_PI / 180.0});
  }
  return out;
}

const SumoLane& laneAt(const SumoNet& net, const std::string& edge, int index) {
  const SumoEdge& e = *net.edge(edge);
  return *std::find_if(e.lanes.begin(), e.lanes.end(), [&](const SumoLane& l) { return l.index == index; });
}

Eigen::Vector2d leftOf(double heading) { return {-std::sin(heading), std::cos(heading)}; }

// A zone's reach into its lane from the right border (m).
double zoneReach(const ConstructionZone& z, const SumoLane& lane) { return z.width > 0 ? z.width : lane.width; }

// The cones of the taper (from the lane's right border in to the zone's inner line) and the
// barriers along the inner line, into the world.
void addConstructionZone(const ConstructionZone& z, const SumoLane& lane, World& world) {
  const double inner = -0.5 * lane.width + zoneReach(z, lane);  // left of the lane's centre
  const double taper_start = std::max(0.0, z.from - z.taper);
  int n = 0;
  const auto name = [&](const char* what) { return fmt::format("{}_{}{}", z.id, what, n++); };
  for (double s = taper_start; s < z.from; s += 1.5) {
    const double f = (s - (z.from - z.taper)) / z.taper;  // 0 at the taper's start, 1 at the zone
    const double outer = -0.5 * lane.width + 0.2, target = inner - 0.2;
    const double lateral = outer + f * (target - outer);
    const PolylinePoint at = pointAtArcLength(lane.shape, s);
    const Eigen::Vector2d dir(std::cos(at.heading), std::sin(at.heading));
    world.objects.push_back(trafficCone(name("cone"), at.xy + lateral * leftOf(at.heading), dir));
  }
  for (double s = z.from; s < z.to - 0.5; s += 2.0) {
    const double length = std::min(1.8, z.to - s);
    const PolylinePoint at = pointAtArcLength(lane.shape, s + 0.5 * length);
    const Eigen::Vector2d dir(std::cos(at.heading), std::sin(at.heading));
    world.objects.push_back(constructionBarrier(name("barrier"), at.xy + (inner - 0.25) * leftOf(at.heading), dir, length));
  }
}

// A stopped stand-in vehicle that covers `from` .. `to` m of a lane, for SUMO's drivers.
BuiltScenario::StandIn standInCovering(const std::string& id, const std::string& edge, const SumoLane& lane, double from,
                                       double to) {
  return BuiltScenario::StandIn{id, fmt::format("{}_{}", kStandInTypePrefix, id), edge, lane.index, to, to - from, lane.width};
}

// A zone that leaves a car at its lane's centre less than kConstructionClearance closes the lane
// for SUMO's drivers: a stand-in covering the taper and the zone.
std::optional<BuiltScenario::StandIn> standInOf(const ConstructionZone& z, const SumoLane& lane) {
  const double free_right = -0.5 * kStandInCarWidth - (-0.5 * lane.width + zoneReach(z, lane));
  if (free_right >= kConstructionClearance) return std::nullopt;
  return standInCovering(z.id, z.edge, lane, std::max(0.0, z.from - z.taper), z.to);
}

// The stand-ins' vehicle types for SUMO (they may drive anywhere: vClass "ignoring").
fs::path writeStandInTypes(const std::vector<BuiltScenario::StandIn>& stand_ins, const fs::path& work) {
  std::string xml = "<additional>\n";
  for (const auto& s : stand_ins) {
    xml += fmt::format("  <vType id=\"{}\" vClass=\"ignoring\" length=\"{:.3f}\" width=\"{:.3f}\" minGap=\"0.5\" "
                       "color=\"1,0.5,0\"/>\n", s.type_id, s.length, s.width);
  }
  const fs::path file = work / "standins.add.xml";
  writeFileAtomically(file, xml + "</additional>\n");
  return file;
}

// A crossing pedestrian as a walker that crosses once: from `kerb_offset` beyond the edge's right
// border (or left) to as far beyond the far border, across the opposite direction's edge too.
Walker crossingWalker(const CrossingPedestrian& p, const SumoNet& net) {
  const SumoEdge& e = *net.edge(p.edge);
  const SumoLane *right = nullptr, *left = nullptr;
  for (const auto& l : e.lanes) {
    if (l.pedestrian_only) continue;
    if (!right || l.index < right->index) right = &l;
    if (!left || l.index > left->index) left = &l;
  }
  const PolylinePoint at = pointAtArcLength(right->shape, p.position);
  const Eigen::Vector2d n = leftOf(at.heading);
  const Eigen::Vector2d near_border = at.xy - 0.5 * right->width * n;
  Eigen::Vector2d far_border = projectOntoPolyline(left->shape, at.xy).xy + 0.5 * left->width * n;
  for (const auto& o : net.edges) {  // the opposite direction's carriageway, where the road has one
    if (!o.isNormal() || o.from != e.to || o.to != e.from) continue;
    for (const auto& l : o.lanes) {
      if (l.pedestrian_only) continue;
      const PolylinePoint q = projectOntoPolyline(l.shape, far_border);
      const Eigen::Vector2d border = q.xy + 0.5 * l.width * n;
      if ((border - near_border).dot(n) > (far_border - near_border).dot(n)) far_border = border;
    }
  }
  // One that waits for the ego starts never, until the episode sees the ego come near.
  const double start = p.start_time.value_or(std::numeric_limits<double>::infinity());
  Walker w{p.id, near_border - p.kerb_offset * n, far_border + p.kerb_offset * n, p.speed, 0.0, true, start};
  if (p.from == "left") std::swap(w.start, w.end);
  return w;
}

// The `static` section and the crossings made concrete: parked vehicles join the actors, zones
// put their objects into the world (and their stand-ins into SUMO), lane closures their stand-ins,
// crossings their walkers.
void addStaticObjects(BuiltScenario& b, const fs::path& work) {
  const ScenarioConfig& c = b.config;
  for (const auto& p : c.static_objects.parked) b.config.actors.push_back(p.actor());
  for (const auto& z : c.static_objects.construction_zones) {
    const SumoLane& lane = laneAt(b.net, z.edge, z.lane);
    addConstructionZone(z, lane, b.world);
    if (auto s = standInOf(z, lane)) b.stand_ins.push_back(*s);
  }
  for (const auto& z : c.static_objects.lane_closures) {
    b.stand_ins.push_back(standInCovering(z.id, z.edge, laneAt(b.net, z.edge, z.lane), z.from, z.to));
  }
  if (!b.stand_ins.empty()) b.files.additional.push_back(writeStandInTypes(b.stand_ins, work));
  for (const auto& p : c.pedestrians) b.world.walkers.push_back(crossingWalker(p, b.net));
}

// Where each crossing that waits for the ego crosses its route (the walker's path meets the route
// centreline there).
std::vector<BuiltScenario::CrossingTrigger> crossingTriggers(const BuiltScenario& b) {
  std::vector<BuiltScenario::CrossingTrigger> out;
  for (const auto& p : b.config.pedestrians) {
    if (!p.start_distance) continue;
    for (std::size_t i = 0; i < b.world.walkers.size(); ++i) {
      const Walker& w = b.world.walkers[i];
      if (w.id == p.id) out.push_back({i, projectOntoPolyline(b.route_centreline, w.start).s, *p.start_distance});
    }
  }
  return out;
}

// The route traffic's trips: through the ego's route edges and, where asked, the edges running the
// other way between the same junctions (oncoming traffic), seeded apart from the random trips.
ThroughTraffic throughTraffic(const ScenarioConfig& c, const SumoNet& net) {
  ThroughTraffic t;
  if (!c.route_traffic || !(c.route_traffic->period > 0)) return t;
  t.period = c.route_traffic->period;
  t.seed = c.seed + 2;  // random trips draw with the seed, pedestrians with seed + 1
  std::set<std::string> added;
  const auto add = [&](const std::string& id) {
    if (added.insert(id).second) t.via_edges.push_back(id);
  };
  for (const auto& id : c.ego.route) {
    add(id);
    const SumoEdge* e = net.edge(id);
    if (!c.route_traffic->oncoming || !e) continue;
    for (const auto& other : net.edges) {
      if (other.isNormal() && other.from == e->to && other.to == e->from) add(other.id);
    }
  }
  return t;
}

SumoScenarioFiles sumoFiles(const ScenarioConfig& c, const SumoNet& net, const fs::path& net_file, const fs::path& work) {
  SumoScenarioFiles files;
  files.net = net_file;
  std::set<std::string> actor_types;
  for (const auto& a : c.actors) actor_types.insert(a.type);
  for (const auto& p : c.static_objects.parked) actor_types.insert(p.type);
  TripGenerationParams trips = c.random_trips.value_or(TripGenerationParams{});
  trips.seed = c.seed;
  // With traffic, its types reach SUMO with its routes and the actors' as an additional file;
  // without, every actor's type (with no weight of its own) as additional files.
  if (c.random_trips) {
    trips.end += c.warmupSeconds();  // the trips' clock starts with the warm-up
    files.routes = generateRoutes(net_file, trips, work / "traffic", throughTraffic(c, net));
    if (!actor_types.empty()) {
      files.additional.push_back(writeActorTypes(actor_types, work / "traffic.rou.xml", work / "traffic"));
    }
    return files;
  }
  trips.vehicle_mix.clear();
  for (const auto& t : actor_types) trips.vehicle_mix.emplace(t, 0.0);
  const VehicleTypeFiles types = writeVehicleTypes(trips.vehicle_mix, work / "traffic");
  files.additional.push_back(types.ego);
  if (!types.standalone.empty()) files.additional.push_back(types.standalone);
  return files;
}

// Each programme names a light of the net, and each phase has a positive duration and a state of
// SUMO's letters, one per link of the light (or one for all).
void checkTrafficLights(const ScenarioConfig& c, const SumoNet& net, const fs::path& file) {
  for (std::size_t i = 0; i < c.traffic_lights.size(); ++i) {
    const auto& tl = c.traffic_lights[i];
    const std::string key = fmt::format("traffic_lights[{}]", i);
    const SumoTrafficLight* light = net.trafficLight(tl.id);
    if (!light) {
      std::vector<std::string> ids;
      for (const auto& t : net.traffic_lights) ids.push_back(t.id);
      fail(file, key + ".id", fmt::format("no traffic light '{}' in the net (it has: {})", tl.id,
                                          ids.empty() ? "none" : fmt::format("{}", fmt::join(ids, ", "))));
    }
    if (tl.phases.empty()) fail(file, key + ".phases", "give at least one phase");
    for (std::size_t k = 0; k < tl.phases.size(); ++k) {
      const auto& p = tl.phases[k];
      const std::string pk = fmt::format("{}.phases[{}]", key, k);
      if (!(p.duration > 0)) fail(file, pk + ".duration", fmt::format("{} is not positive", p.duration));
      if (p.state.size() != 1 && static_cast<int>(p.state.size()) != light->links) {
        fail(file, pk + ".state", fmt::format("'{}' has {} letters; light '{}' has {} links (or give one letter for all)",
                                              p.state, p.state.size(), tl.id, light->links));
      }
      if (p.state.find_first_not_of("rRyYgGsuoO") != std::string::npos) {
        fail(file, pk + ".state", "'" + p.state + "': SUMO's signal letters are r, y, g, G, s, u, o, O");
      }
    }
  }
}

// The net file a scenario names: beside the scenario, or below $SUMO_HOME.
fs::path sourceNet(const ScenarioNet& net, const fs::path& scenario_file) {
  fs::path path;
  std::string key = "net.file";
  if (!net.file.empty()) {
    path = scenario_file.parent_path() / net.file;
  } else {
    key = "net.sumo_home";
    const char* home = std::getenv("SUMO_HOME");
    if (!home || !*home) fail(scenario_file, key, "SUMO_HOME is not set (scripts/env.sh sets it)");
    path = fs::path(home) / net.sumo_home;
  }
  if (!fs::is_regular_file(path)) fail(scenario_file, key, "no such file: " + path.string());
  return path;
}
}  // namespace

BuiltScenario buildScenario(const ScenarioConfig& c, const fs::path& scenario_file, const fs::path& work) {
  if (!(c.duration > 0)) fail(scenario_file, "duration", "must be positive");
  fs::create_directories(work);
  BuiltScenario b;
  b.config = c;
  b.source = scenario_file;
  const fs::path net_file = work / "net.net.xml";
  if (c.net.generate) {
    NetGenerationParams np = *c.net.generate;
    np.seed = c.seed;
    generateNet(np, net_file, c.net.junction_type == "default" ? "" : c.net.junction_type);
  } else if (!c.net.file.empty() || !c.net.sumo_home.empty()) {
    const fs::path given = sourceNet(c.net, scenario_file);
    fs::copy_file(given, net_file, fs::copy_options::overwrite_existing);
  } else {
    fail(scenario_file, "net", "give 'file', 'sumo_home' or 'generate'");
  }
  b.net = SumoNet::load(net_file);
  checkNames(c, b.net, scenario_file);
  checkTrafficLights(c, b.net, scenario_file);
  b.files = sumoFiles(c, b.net, net_file, work);  // (the parked vehicles' types are among the actors')
  WorldParams wp = c.world;
  wp.seed = c.seed;
  b.world = buildWorld(b.net, wp);
  addStaticObjects(b, work);
  b.map = mapExpansionOf(b.net, b.world);
  b.parked = parkedPoses(b.config, b.net);
  b.route_centreline = routeCentreline(c, b.net);
  b.route_length = polylineLength(b.route_centreline) - c.ego.position;
  b.crossing_triggers = crossingTriggers(b);
  return b;
}

}  // namespace occloop
