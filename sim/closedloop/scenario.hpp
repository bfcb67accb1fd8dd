#pragma once
// A closed-loop scenario as data (scenarios/*.yaml, strict like every config):
//
//   name: stopped_vehicle
//   seed: 3                      # SUMO's seed, and the world's and the traffic's
//   duration: 20                 # s
//   mode: reactive               # SUMO's drivers see the ego and react to it (or non_reactive)
//   net: {generate: {kind: grid, grid_number: 2, grid_length: 300, lanes: 1}}   # or {file: town.net.xml}
//                                # or {sumo_home: tools/game/ramp/ramp.net.xml} (relative to $SUMO_HOME)
//   random_trips: {end: 60, vehicle_period: 5, pedestrians: false}              # optional seeded traffic
//   route_traffic: {period: 3, oncoming: true}   # seeded trips through the ego's route (default with random_trips)
//   warmup: 60                   # s the traffic runs before the ego enters (default 60 with random_trips)
//   traffic_lights: [{id: B0, phases: [{state: r, duration: 15}, {state: G, duration: 30}]}]  # optional
//   world: {building_probability: 0.5}                                          # the static world
//   actors:                      # placed at (edge, lane, position, depart) with a speed
//     - {id: blocker, type: truck_pipes, edge: A0B0, lane: 0, position: 120, speed: 0, stop_at: 0}
//     - {id: lead, edge: A0B0, position: 40, speed: 10, stop_position: 200}   # brakes to stop there
//   static:                      # what stands still for the whole episode
//     construction_zones: [{id: works, edge: A0B0, lane: 0, from: 80, to: 110, width: 0}]
//     lane_closures: [{id: boom, edge: A0B0, lane: 0, from: 140, to: 160}]   # for SUMO's drivers only
//     parked: [{id: bus, type: bus, edge: A0B0, lane: 0, position: 95, lateral_offset: -1.2}]
//   pedestrians: [{id: child, edge: A0B0, position: 100, from: right, start_distance: 20}]  # mid-block
//   visibility: {boxes: true, occupancy: true}   # every row sees what the rig sees (occlusion)
//   ego: {route: [A0B0, B0B1], lane: 0, position: 10, speed: 8}
//   tags: [irregular_object]
//   description: "a car stopped in the lane; every representation must stop"   # one line
//   seeds: [3, 4, 5]             # a run per seed (overrides `seed`): a result is not one draw
//   criteria: {no_at_fault_collision: true, min_route_completion: 0.3}        # pass conditions
//   expect: [{row: "Bbox GT", fails: [no_at_fault_collision], reason: "..."}]  # known failures
//
// Names that need the net (edges, lanes, positions) are checked when the scenario is built.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "sim/sensors/visibility_filter.hpp"
#include "sim/traffic/scenario_generation.hpp"
#include "sim/traffic/traffic_sim.hpp"
#include "sim/world/sumo_net.hpp"
#include "sim/world/world.hpp"
#include "core/formats/nuscenes/map_expansion.hpp"

namespace occloop {

struct ScenarioNet {
  std::string file;                             // a .net.xml, relative to the scenario file
  std::string sumo_home;                        // or a net that SUMO installs, relative to $SUMO_HOME
  std::optional<NetGenerationParams> generate;  // or a netgenerate recipe
  std::string junction_type = "default";        // of a generated net: traffic_light signals every junction
  template <class A>
  void visit(A& a) {
    a("file", file);
    a("sumo_home", sumo_home);
    a("generate", generate);
    a.oneOf("junction_type", junction_type, {"default", "priority", "traffic_light", "right_before_left", "allway_stop"});
  }
};

// A traffic light's programme for the episode, replacing the net's: the phases in a cycle from
// `offset` s into it. A state is SUMO's letters, one per controlled link (r red, y yellow, G
// green with priority, g green without), or a single letter for every link.
struct SignalPhase {
  std::string state;
  double duration = 0.0;  // s
  template <class A>
  void visit(A& a) {
    a.required("state", state);
    a.required("duration", duration, Domain::openClosed(0, 3600));
  }
};

struct TrafficLightProgramme {
  std::string id;  // the tlLogic id (a junction's id in netgenerate's nets)
  std::vector<SignalPhase> phases;
  double offset = 0.0;
  // The state (expanded to `links` letters) at time t of the episode.
  std::string stateAt(double t, int links) const;
  template <class A>
  void visit(A& a) {
    a.required("id", id);
    a.required("phases", phases);
    a("offset", offset, Domain::nonNegative());
  }
};

// A scripted lane change (a cut-in ahead of the ego): at `at` s the actor moves to lane `lane` of
// the edge it is on within `duration` s, whatever the gap.
struct ActorLaneChange {
  double at = 0.0;
  int lane = 0;
  double duration = 2.0;
  template <class A>
  void visit(A& a) {
    a.required("at", at, Domain::closed(0, 3600));
    a.required("lane", lane);
    a("duration", duration, Domain::openClosed(0, 3600));
  }
};

struct ScenarioActor {
  std::string id;
  std::string type = "car";         // a vehicle type of sim/world/actor_shapes (irregular ones included)
  std::string edge;                 // where it departs
  std::vector<std::string> route;   // empty: the departure edge alone
  int lane = 0;
  double position = 0.0;            // m from the lane's start
  double depart = 0.0;              // s after the start
  double speed = 0.0;               // m/s at departure
  std::optional<double> stop_at;    // s: from then on it stands still (0: a stopped vehicle)
  // Or "stop at s": SUMO's driver brakes to stand (for good) with its front at `stop_position` m
  // along its lane of `stop_edge` (default: the departure edge; else an edge of its route).
  std::optional<double> stop_position;
  std::string stop_edge;
  const std::string& stopEdge() const { return stop_edge.empty() ? edge : stop_edge; }
  std::optional<ActorLaneChange> lane_change;
  // Parked off its lane's centre: the body centre `lateral_offset` m to the left of the lane at
  // `position`, turned by `heading_offset_deg` (counter-clockwise). A parked actor stands still
  // and is held at that pose for the whole episode (SUMO's drivers see it on the nearest lane).
  double lateral_offset = 0.0;
  double heading_offset_deg = 0.0;
  bool parked() const { return lateral_offset != 0.0 || heading_offset_deg != 0.0; }
  template <class A>
  void visit(A& a) {
    a.required("id", id);
    a("type", type);
    a.required("edge", edge);
    a("route", route);
    a("lane", lane);
    a("position", position, Domain::closed(0, 100000));
    a("depart", depart, Domain::closed(0, 3600));
    a("speed", speed, Domain::closed(0, 100));
    a("stop_at", stop_at, Domain::closed(0, 3600));
    a("stop_position", stop_position, Domain::closed(0, 100000));
    a("stop_edge", stop_edge);
    a("lane_change", lane_change);
    a("lateral_offset", lateral_offset, Domain::closed(-20, 20));
    a("heading_offset_deg", heading_offset_deg, Domain::closed(-360, 360));
  }
};

// A vehicle parked for the whole episode (the `static` section): an actor that never moves, at
// (edge, lane, position), `lateral_offset` m to the left of the lane's centre (negative: to the
// right, towards the kerb) and turned by `heading_offset_deg`. SUMO's drivers see a stopped
// vehicle on the nearest lane.
struct ParkedVehicle {
  std::string id;
  std::string type = "car";
  std::string edge;
  int lane = 0;
  double position = 0.0;
  double lateral_offset = 0.0;
  double heading_offset_deg = 0.0;
  ScenarioActor actor() const;  // the actor it is
  template <class A>
  void visit(A& a) {
    a.required("id", id);
    a("type", type);
    a.required("edge", edge);
    a("lane", lane);
    a.required("position", position, Domain::closed(0, 100000));
    a("lateral_offset", lateral_offset, Domain::closed(-20, 20));
    a("heading_offset_deg", heading_offset_deg, Domain::closed(-360, 360));
  }
};

// A construction zone on a lane (the `static` section): a taper of cones angled in over `taper` m
// before `from`, then barriers from `from` to `to` m along the lane, reaching `width` m into the
// lane from its right border (0: the whole lane). For SUMO's drivers a zone that leaves a car at
// the lane's centre no room (see kConstructionClearance) closes the lane there: a stopped stand-in
// vehicle covers the zone, so reactive traffic changes lanes or queues instead of driving through
// the cones.
struct ConstructionZone {
  std::string id;
  std::string edge;
  int lane = 0;
  double from = 0.0, to = 0.0;  // m along the lane
  double width = 0.0;           // m into the lane from its right border; 0: all of it
  double taper = 6.0;           // m
  template <class A>
  void visit(A& a) {
    a.required("id", id);
    a.required("edge", edge);
    a("lane", lane);
    a.required("from", from, Domain::nonNegative());
    a.required("to", to, Domain::nonNegative());
    a("width", width, Domain::closed(0, 20));
    a("taper", taper, Domain::closed(0, 1000));
  }
};

// A stretch of a lane closed for SUMO's drivers alone (the `static` section): nothing is added to
// the project's world, but a stopped stand-in vehicle covers `from` .. `to` m along the lane, so
// that reactive traffic does not drive through what only the project's side has there (a crane's
// boom overhanging the lane, a load reaching past its vehicle's lane).
struct LaneClosure {
  std::string id;
  std::string edge;
  int lane = 0;
  double from = 0.0, to = 0.0;  // m along the lane
  template <class A>
  void visit(A& a) {
    a.required("id", id);
    a.required("edge", edge);
    a("lane", lane);
    a.required("from", from, Domain::nonNegative());
    a.required("to", to, Domain::nonNegative());
  }
};

struct ScenarioStatic {
  std::vector<ConstructionZone> construction_zones;
  std::vector<LaneClosure> lane_closures;
  std::vector<ParkedVehicle> parked;
  template <class A>
  void visit(A& a) {
    a("construction_zones", construction_zones);
    a("lane_closures", lane_closures);
    a("parked", parked);
  }
};

// A pedestrian crossing the road mid-block. SUMO 1.15's walkers cross only at crossings, so the
// project moves this one by position (SUMO's drivers do not see it): it waits `kerb_offset` m
// beyond the road's border on the `from` side of `edge` at `position` m along it, steps out at
// `start_time` s or when the ego's front comes within `start_distance` m of it along the ego's
// route (one of the two: a distance gives every planner the same situation, whatever its
// speed), walks straight across the edge and the opposite direction's edge (where the road has
// one) at `speed`, and stands `kerb_offset` m beyond the far border.
struct CrossingPedestrian {
  std::string id;
  std::string edge;
  double position = 0.0;      // m along the edge's first lane
  std::string from = "right";  // the side of the edge (in its direction) it starts on
  std::optional<double> start_time;      // s
  std::optional<double> start_distance;  // m
  double speed = 1.4;         // m/s
  double kerb_offset = 0.5;   // m
  template <class A>
  void visit(A& a) {
    a.required("id", id);
    a.required("edge", edge);
    a.required("position", position, Domain::closed(0, 100000));
    a.oneOf("from", from, {"right", "left"});
    a("start_time", start_time, Domain::closed(0, 3600));
    a("start_distance", start_distance, Domain::closed(0, 1000));
    a("speed", speed, Domain::closed(0, 100));
    a("kerb_offset", kerb_offset, Domain::closed(0, 10));
  }
};

// Random trips that meet the ego: randomTrips.py again with the ego's route edges (and, where
// `oncoming`, the edges that run the other way between the same junctions) as each trip's way
// point, seeded by the scenario's seed. A period of 0 adds none.
struct RouteTrafficParams {
  double period = 3.0;  // s between departures, over random_trips' begin..end
  bool oncoming = true;
  template <class A>
  void visit(A& a) {
    a("period", period, Domain::closed(0, 100000));
    a("oncoming", oncoming);
  }
};

// The warm-up of a scenario with random trips when it names none (s): long enough for trips from
// the fringe to cross a town of a few blocks before the ego enters.
inline constexpr double kDefaultTrafficWarmup = 60.0;

struct ScenarioEgo {
  std::vector<std::string> route;  // SUMO edges, in order
  int lane = 0;
  double position = 5.0;  // m along the first edge's lane (the body centre)
  double speed = 0.0;     // m/s at the start
  template <class A>
  void visit(A& a) {
    a.required("route", route);
    a("lane", lane);
    a("position", position, Domain::closed(0, 100000));
    a("speed", speed, Domain::closed(0, 100));
  }
};

// Pass conditions of a scenario (occloop regress), each reported by name when it fails. A bound
// of 0 is not checked.
struct ScenarioCriteria {
  bool no_at_fault_collision = true;
  bool no_red_light_violation = true;
  bool drivable_compliant = false;    // the ego's box stays on drivable ground throughout
  double min_score = 0.0;             // the closed-loop score, 0..1
  double min_route_completion = 0.0;  // 0..1
  double min_progress_ratio = 0.0;    // the ego's progress over the expert's
  double max_deceleration = 0.0;      // m/s^2: the hardest braking allowed
  double min_ttc_s = 0.0;             // s: the least time to collision allowed
  // The least share of the episode's steps with an actor within the scoring's `actor_near_m` of
  // the ego: a traffic scenario whose traffic never comes fails for that reason.
  double min_actor_share = 0.0;
  template <class A>
  void visit(A& a) {
    a("no_at_fault_collision", no_at_fault_collision);
    a("no_red_light_violation", no_red_light_violation);
    a("drivable_compliant", drivable_compliant);
    a("min_score", min_score, Domain::fraction());
    a("min_route_completion", min_route_completion, Domain::fraction());
    a("min_progress_ratio", min_progress_ratio, Domain::nonNegative());
    a("max_deceleration", max_deceleration, Domain::nonNegative());
    a("min_ttc_s", min_ttc_s, Domain::nonNegative());
    a("min_actor_share", min_actor_share, Domain::fraction());
  }
};
// The criteria's names, as `expect` and the reports spell them.
const std::vector<std::string>& scenarioCriterionNames();

// A row meant to fail here (the box planner on the protruding load): those criteria failing is
// its expected result, not a regression.
struct ExpectedFailure {
  std::string row;                 // a row label of the regression's config
  std::vector<std::string> fails;  // criterion names
  std::string reason;
  template <class A>
  void visit(A& a) {
    a.required("row", row);
    a.required("fails", fails);
    a("reason", reason);
  }
};

struct ScenarioConfig {
  std::string name;
  std::uint64_t seed = 1;
  double duration = 20.0;  // s
  // reactive: SUMO's drivers see the ego and react to it; non_reactive: the traffic of the
  // expert's run (SUMO driving the ego's route) replayed by position, whatever the ego does
  std::string mode = "reactive";
  ScenarioNet net;
  std::vector<TrafficLightProgramme> traffic_lights;
  // Seeded background traffic. Its begin and end count on the traffic's clock, which starts
  // `warmup` s before the episode; the end is extended by the warm-up, so trips keep departing
  // as long into the episode as without one.
  std::optional<TripGenerationParams> random_trips;
  std::optional<RouteTrafficParams> route_traffic;  // loadScenario fills the default with random trips
  // s the traffic (random trips, programmed lights) runs alone before the scripted actors and the
  // ego enter; loadScenario fills kDefaultTrafficWarmup with random trips, 0 without.
  std::optional<double> warmup;
  WorldParams world;
  std::vector<ScenarioActor> actors;
  ScenarioStatic static_objects;              // `static`: construction zones, parked vehicles
  std::vector<CrossingPedestrian> pedestrians;  // scripted mid-block crossings
  // The rig's view for every row here (an occlusion scenario): what the cameras and LiDAR could
  // not see is removed from the observation, replacing the experiment's `params.visibility`.
  std::optional<VisibilityParams> visibility;
  ScenarioEgo ego;
  std::vector<std::string> tags;
  std::string description;  // what it tests, and which representation it should separate
  std::vector<std::uint64_t> seeds;  // a run per seed; empty: `seed` alone
  ScenarioCriteria criteria;
  std::vector<ExpectedFailure> expect;
  double warmupSeconds() const { return warmup.value_or(0.0); }
  // The seeds to run: `seeds`, or `seed`.
  std::vector<std::uint64_t> seedList() const { return seeds.empty() ? std::vector<std::uint64_t>{seed} : seeds; }
  // The expected failure of a row, or null.
  const ExpectedFailure* expected(const std::string& row) const;
  template <class A>
  void visit(A& a) {
    a.required("name", name);
    a("seed", seed);
    a("duration", duration, Domain::openClosed(0, 3600));
    a.oneOf("mode", mode, {"reactive", "non_reactive"});
    a.required("net", net);
    a("traffic_lights", traffic_lights);
    a("random_trips", random_trips);
    a("route_traffic", route_traffic);
    a("warmup", warmup, Domain::closed(0, 3600));
    a("world", world);
    a("actors", actors);
    a("static", static_objects);
    a("pedestrians", pedestrians);
    a("visibility", visibility);
    a.required("ego", ego);
    a("tags", tags);
    a("description", description);
    a("seeds", seeds);
    a("criteria", criteria);
    a("expect", expect);
  }
};

// Loads a scenario file; throws ConfigError naming the file, line and key (an `expect` naming an
// unknown criterion or a row twice, a seed listed twice, a negative bound, included).
ScenarioConfig loadScenario(const std::filesystem::path& file);
// Throws ConfigError "<file>: <key>: <what>", the form of every scenario check's error.
[[noreturn]] void scenarioKeyError(const std::filesystem::path& file, const std::string& key, const std::string& what);

// How far (m) a construction zone may reach into a lane before it closes the lane for SUMO's
// drivers: a car 1.8 m wide at the lane's centre keeps 0.3 m from it.
inline constexpr double kConstructionClearance = 0.3;
inline constexpr double kStandInCarWidth = 1.8;

// A scenario made concrete in a work folder: SUMO's files, the net, the static world and its map.
// Its config's actors include the parked vehicles of `static`; its world holds the construction
// zones' cones and barriers and the crossing pedestrians (walkers that cross once).
struct BuiltScenario {
  ScenarioConfig config;
  std::filesystem::path source;  // the scenario file
  SumoScenarioFiles files;
  SumoNet net;
  World world;
  nuscenes::MapExpansion map;
  struct ParkedPose {
    std::string id;
    Eigen::Vector2d center;
    double yaw = 0.0;
  };
  std::vector<ParkedPose> parked;                 // the parked actors' poses, world frame
  // The construction zones' and lane closures' stand-ins for SUMO: a stopped vehicle of type
  // `type_id` (its length the zone's) with its front at `front` m along (edge, lane).
  struct StandIn {
    std::string id, type_id, edge;
    int lane = 0;
    double front = 0.0, length = 0.0, width = 0.0;
  };
  std::vector<StandIn> stand_ins;
  // Crossings that wait for the ego: walker `walker` of the world steps out when the ego's front
  // reaches `route_arc` - `distance` m along the route centreline (until then it waits).
  struct CrossingTrigger {
    std::size_t walker = 0;
    double route_arc = 0.0, distance = 0.0;
  };
  std::vector<CrossingTrigger> crossing_triggers;
  std::vector<Eigen::Vector2d> route_centreline;  // the ego's lane along its route, world frame
  double route_length = 0.0;                      // m along the centreline from the ego's start
};

// Generates or copies the net, writes the vehicle types (and random trips), builds the world, and
// checks every name against the net: a missing edge, a lane that is not there or a position past
// the lane's end is a ConfigError naming the file, the key and the value.
BuiltScenario buildScenario(const ScenarioConfig& config, const std::filesystem::path& scenario_file,
                            const std::filesystem::path& work_dir);

}  // namespace occloop
