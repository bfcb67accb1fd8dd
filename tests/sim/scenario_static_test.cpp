// The static part of a scenario and its scripted pedestrians: construction zones put cones and
// barriers into the world and, where they leave a car no room, close the lane for SUMO's drivers
// (who then change lanes before the taper), and so do lane closures; an actor stops at a
// position; parked vehicles are stopped actors; a mid-block crossing waits, crosses once and
// stands; the occluded pedestrian is invisible behind its bus until it steps out; the expert's run is cached exactly and recorded again when its key changes.

#include <gtest/gtest.h>

#include <cmath>

#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "core/geometry/polyline.hpp"
#include "core/vehicle/vehicle_params.hpp"
#include "sim/closedloop/closed_loop_runner.hpp"
#include "sim/closedloop/scenario.hpp"
#include "sim/world/observe.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

const std::string kNet =
    "net: {generate: {kind: grid, grid_number: 2, grid_length: 300, lanes: 2, sidewalks: false, crossings: false}}\n"
    "world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0}\n";

BuiltScenario buildText(const testing::TempDir& dir, const std::string& name, const std::string& body) {
  testing::writeText(dir / (name + ".yaml"), "name: " + name + "\n" + kNet + body);
  return buildScenario(loadScenario(dir / (name + ".yaml")), dir / (name + ".yaml"), dir / ("work_" + name));
}

BuiltScenario buildLibrary(const std::string& file, const testing::TempDir& dir, const std::string& mode = "") {
  const auto path = testing::projectRoot() / "scenarios" / file;
  ScenarioConfig c = loadScenario(path);
  if (!mode.empty()) c.mode = mode;
  return buildScenario(c, path, dir / "work");
}

const SumoLane& lane0(const BuiltScenario& b, const std::string& edge) { return b.net.edge(edge)->lanes.at(0); }

// An actor's offset (m, left positive) from the centre of lane 0 of A0B0 when it first reaches
// `s` m along it in an expert run (NaN if it never does).
double lateralOfAt(const BuiltScenario& b, const ExpertRun& run, const std::string& id, double s) {
  const SumoLane& lane = b.net.edge("A0B0")->lanes.at(0);
  for (const auto& step : run.traffic) {
    for (const auto& a : step) {
      if (a.id != id) continue;
      const PolylinePoint at = projectOntoPolyline(lane.shape, a.center.head<2>());
      if (at.s >= s) return at.lateral;
    }
  }
  return std::nan("");
}

TEST(ScenarioStatic, MalformedStaticEntriesNameFileKeyAndValue) {
  testing::TempDir dir;
  const std::string ego = "ego: {route: [A0B0], position: 10}\n";
  OCCLOOP_EXPECT_THROW_WITH(
      buildText(dir, "a", ego + "static: {construction_zones: [{id: z, edge: A0B0, from: 80, to: 60}]}\n"), ConfigError,
      "a.yaml", "static.construction_zones[0].to", "60");
  OCCLOOP_EXPECT_THROW_WITH(
      buildText(dir, "b", ego + "static: {construction_zones: [{id: z, edge: A0B0, from: 60, to: 80, width: 5}]}\n"),
      ConfigError, "b.yaml", "static.construction_zones[0].width", "5");
  OCCLOOP_EXPECT_THROW_WITH(
      buildText(dir, "c", ego + "static: {construction_zones: [{id: z, edge: Q1, from: 60, to: 80}]}\n"), ConfigError,
      "c.yaml", "static.construction_zones[0].edge", "Q1");
  OCCLOOP_EXPECT_THROW_WITH(buildText(dir, "d", ego + "actors: [{id: x, edge: A0B0, position: 50}]\n"
                                                      "static: {parked: [{id: x, edge: A0B0, position: 90}]}\n"),
                            ConfigError, "d.yaml", "static.parked[0].id", "taken");
  OCCLOOP_EXPECT_THROW_WITH(buildText(dir, "e", ego + "pedestrians: [{id: p, edge: A0B0, position: 90, start_time: 1, speed: 0}]\n"),
                            ConfigError, "e.yaml", "pedestrians[0].speed", "0");
  OCCLOOP_EXPECT_THROW_WITH(buildText(dir, "f", ego + "actors: [{id: occloop_standin_x, edge: A0B0, position: 50}]\n"),
                            ConfigError, "f.yaml", "actors[0].id", "occloop_standin");
  OCCLOOP_EXPECT_THROW_WITH(buildText(dir, "h", ego + "actors: [{id: x, edge: A0B0, position: 50, stop_at: 3, stop_position: 90}]\n"),
                            ConfigError, "h.yaml", "actors[0].stop_position", "not both");
  OCCLOOP_EXPECT_THROW_WITH(buildText(dir, "i", ego + "actors: [{id: x, edge: A0B0, position: 50, stop_position: 40}]\n"),
                            ConfigError, "i.yaml", "actors[0].stop_position", "40");
  OCCLOOP_EXPECT_THROW_WITH(
      buildText(dir, "j", ego + "actors: [{id: x, edge: A0B0, position: 50, stop_position: 40, stop_edge: B0B1}]\n"),
      ConfigError, "j.yaml", "actors[0].stop_edge", "B0B1");
  OCCLOOP_EXPECT_THROW_WITH(buildText(dir, "k", ego + "static: {lane_closures: [{id: c, edge: A0B0, from: 90, to: 90}]}\n"),
                            ConfigError, "k.yaml", "static.lane_closures[0].to", "90");
  OCCLOOP_EXPECT_THROW_WITH(buildText(dir, "l", ego + "static: {lane_closures: [{id: c, edge: A0B0, lane: 4, from: 9, to: 90}]}\n"),
                            ConfigError, "l.yaml", "static.lane_closures[0].lane", "4");
  testing::writeText(dir / "g.yaml", "name: g\n" + kNet + ego + "pedestrians: [{id: p, edge: A0B0, position: 9, start_time: 1, from: up}]\n");
  OCCLOOP_EXPECT_THROW_WITH(loadScenario(dir / "g.yaml"), ConfigError, "g.yaml:5", "pedestrians[0].from", "up");
}

TEST(ScenarioStatic, AZoneThatLeavesACarNoRoomClosesTheLaneForSumo) {
  testing::TempDir dir;
  const std::string ego = "ego: {route: [A0B0], position: 10}\n";
  const BuiltScenario narrow = buildText(dir, "narrow", ego + "static: {construction_zones: [{id: w, edge: A0B0, from: 100, to: 130, width: 1.6, taper: 10}]}\n");
  const BuiltScenario edge = buildText(dir, "edge", ego + "static: {construction_zones: [{id: w, edge: A0B0, from: 100, to: 130, width: 0.3}]}\n");
  // Cones in the taper, barriers along the zone, all on the lane's right part and within the zone.
  int cones = 0, barriers = 0;
  const SumoLane& lane = lane0(narrow, "A0B0");
  for (const auto& o : narrow.world.objects) {
    if (o.id.rfind("w_", 0) != 0) continue;  // the zone's own objects (not the world's poles and signs)
    const PolylinePoint at = projectOntoPolyline(lane.shape, o.annotation->center.head<2>());
    cones += o.category == "movable_object.trafficcone";
    barriers += o.category == "movable_object.barrier";
    EXPECT_GE(at.s, 89.9) << o.id;
    EXPECT_LE(at.s, 130.1) << o.id;
    EXPECT_LT(at.lateral, -0.5 * lane.width + 1.6) << o.id;  // inside the zone's reach
    EXPECT_GT(at.lateral, -0.5 * lane.width) << o.id;
  }
  EXPECT_GE(cones, 6);
  EXPECT_GE(barriers, 14);
  ASSERT_EQ(narrow.stand_ins.size(), 1u);
  EXPECT_NEAR(narrow.stand_ins[0].front, 130.0, 1e-9);
  EXPECT_NEAR(narrow.stand_ins[0].length, 40.0, 1e-9);
  EXPECT_TRUE(edge.stand_ins.empty()) << "0.3 m leaves a car at the lane's centre room";
}

// The lead car ahead of the ego would drive into the cones; with the lane closed for SUMO it
// changes to the left lane before the taper, and the stand-in never reaches the project's sensing.
TEST(ScenarioStatic, SumosDriversChangeLanesBeforeAClosedLane) {
  testing::TempDir dir;
  const BuiltScenario with_zone = buildLibrary("construction_zone.yaml", dir, "non_reactive");
  ScenarioConfig open = with_zone.config;
  open.static_objects.construction_zones.clear();
  open.actors.erase(std::remove_if(open.actors.begin(), open.actors.end(), [](const ScenarioActor& a) { return a.id != "lead_car"; }),
                    open.actors.end());
  const BuiltScenario without = buildScenario(open, with_zone.source, dir / "work_open");
  const ExpertRun closed_run = recordExpert(with_zone), open_run = recordExpert(without);
  EXPECT_GT(lateralOfAt(with_zone, closed_run, "lead_car", 140.0), 2.5) << "in the left lane at the taper";
  EXPECT_LT(std::abs(lateralOfAt(without, open_run, "lead_car", 140.0)), 0.5) << "without the zone it keeps its lane";
  bool stand_in_in_sumo = false;
  for (const auto& a : closed_run.traffic.at(10)) stand_in_in_sumo = stand_in_in_sumo || isStandIn(a);
  EXPECT_TRUE(stand_in_in_sumo);
  for (const auto& s : sceneShapes(with_zone.world, closed_run.traffic.at(10), 1.0, "ego")) {
    EXPECT_EQ(s.id.rfind(kStandInTypePrefix, 0), std::string::npos) << s.id;
  }
}

// A lane closure adds nothing to the project's world, yet SUMO's drivers keep out of it: the car
// ahead of the ego changes to the left lane before it.
TEST(ScenarioStatic, SumosDriversChangeLanesBeforeALaneClosure) {
  testing::TempDir dir;
  const std::string body = "ego: {route: [A0B0], position: 10}\nmode: non_reactive\n"
                           "actors: [{id: lead_car, type: car, edge: A0B0, lane: 0, position: 60, speed: 8}]\n";
  const BuiltScenario closed = buildText(dir, "closed", body + "static: {lane_closures: [{id: boom, edge: A0B0, from: 140, to: 160}]}\n");
  const BuiltScenario open = buildText(dir, "open", body);
  EXPECT_EQ(closed.world.objects.size(), open.world.objects.size());
  ASSERT_EQ(closed.stand_ins.size(), 1u);
  EXPECT_NEAR(closed.stand_ins[0].front, 160.0, 1e-9);
  EXPECT_NEAR(closed.stand_ins[0].length, 20.0, 1e-9);
  EXPECT_GT(lateralOfAt(closed, recordExpert(closed), "lead_car", 150.0), 2.5) << "in the left lane beside the closure";
  EXPECT_LT(std::abs(lateralOfAt(open, recordExpert(open), "lead_car", 150.0)), 0.5) << "without it, it keeps its lane";
}

// "Stop at s": the bus brakes to stand with its front at its stop position and stays there.
TEST(ScenarioStatic, AnActorThatStopsAtAPositionStandsThere) {
  testing::TempDir dir;
  const BuiltScenario b = buildLibrary("bus_stop_ahead.yaml", dir, "non_reactive");
  const ExpertRun run = recordExpert(b);
  const SumoLane& lane = lane0(b, "A0B0");
  double last_front = -1, last_speed = -1, earlier_speed = -1;
  for (std::size_t k = 0; k < run.traffic.size(); ++k) {
    for (const auto& a : run.traffic[k]) {
      if (a.id != "bus") continue;
      last_front = projectOntoPolyline(lane.shape, a.frontBumper()).s;
      last_speed = a.speed;
      if (k == 20) earlier_speed = a.speed;
    }
  }
  EXPECT_GT(earlier_speed, 5.0) << "driving before its stop";
  EXPECT_NEAR(last_front, 180.0, 1.0);
  EXPECT_NEAR(last_speed, 0.0, 1e-6);
}

// An actor of a type of the random traffic's mix (a vehicle cannot name a type inside SUMO's
// distribution) gets its type on its own and is inserted, whether a trip drew the type or not.
TEST(ScenarioStatic, ActorsOfTheRandomTrafficsTypesAreInserted) {
  testing::TempDir dir;
  const BuiltScenario b = buildText(dir, "t", "ego: {route: [A0B0], position: 10}\nseed: 2\nmode: non_reactive\n"
                                              "random_trips: {end: 4, vehicle_period: 2, pedestrians: false, vehicle_mix: {car: 1, bus: 0.001}}\n"
                                              "actors: [{id: x, type: bus, edge: A0B0, position: 90, speed: 5},\n"
                                              "         {id: y, type: car, edge: A0B0, position: 60, speed: 5}]\n");
  const ExpertRun run = recordExpert(b);
  bool bus = false, car = false;
  for (const auto& a : run.traffic.at(5)) {
    bus = bus || (a.id == "x" && a.type_id == "bus");
    car = car || (a.id == "y" && a.type_id == "car");
  }
  EXPECT_TRUE(bus);
  EXPECT_TRUE(car);
}

TEST(ScenarioStatic, AParkedVehicleIsAStoppedActorAtItsPose) {
  testing::TempDir dir;
  const BuiltScenario b = buildLibrary("occluded_pedestrian.yaml", dir);
  ASSERT_EQ(b.parked.size(), 1u);
  EXPECT_EQ(b.parked[0].id, "parked_bus");
  const PolylinePoint at = projectOntoPolyline(lane0(b, "A0B0").shape, b.parked[0].center);
  EXPECT_NEAR(at.s, 110.0, 0.05);
  EXPECT_NEAR(at.lateral, -2.9, 0.05);
  const auto& actors = b.config.actors;
  const auto bus = std::find_if(actors.begin(), actors.end(), [](const ScenarioActor& a) { return a.id == "parked_bus"; });
  ASSERT_NE(bus, actors.end());
  EXPECT_EQ(bus->type, "bus");
  EXPECT_TRUE(bus->parked());
}

TEST(ScenarioStatic, AMidBlockPedestrianWaitsCrossesOnceAndStands) {
  testing::TempDir dir;
  testing::writeText(dir / "x.yaml", "name: x\nnet: {generate: {kind: grid, grid_number: 2, grid_length: 300, lanes: 1, "
                                     "sidewalks: false, crossings: false}}\nego: {route: [A0B0], position: 10}\n"
                                     "pedestrians: [{id: walker, edge: A0B0, position: 118, start_time: 7.5, kerb_offset: 1.0}]\n");
  const BuiltScenario b = buildScenario(loadScenario(dir / "x.yaml"), dir / "x.yaml", dir / "work");
  const auto w = std::find_if(b.world.walkers.begin(), b.world.walkers.end(), [](const Walker& x) { return x.id == "walker"; });
  ASSERT_NE(w, b.world.walkers.end());
  EXPECT_TRUE(b.crossing_triggers.empty());
  const SumoLane& lane = lane0(b, "A0B0");
  const auto lateralAt = [&](double t, double* speed) {
    Eigen::Vector2d p, v;
    double yaw = 0;
    w->poseAt(t, p, yaw, v);
    *speed = v.norm();
    EXPECT_NEAR(projectOntoPolyline(lane.shape, p).s, 118.0, 0.05);
    return projectOntoPolyline(lane.shape, p).lateral;
  };
  double v = 0;
  // 1 m beyond the right border (lane 3.2 m wide) until 7.5 s, standing.
  EXPECT_NEAR(lateralAt(0.0, &v), -2.6, 0.05);
  EXPECT_EQ(v, 0.0);
  EXPECT_NEAR(lateralAt(7.4, &v), -2.6, 0.05);
  // Walking at 1.4 m/s across, then standing 1 m beyond the opposite carriageway's border.
  EXPECT_NEAR(lateralAt(8.5, &v), -2.6 + 1.4, 0.05);
  EXPECT_NEAR(v, 1.4, 1e-9);
  EXPECT_NEAR(lateralAt(60.0, &v), 1.6 + 3.2 + 1.0, 0.1);
  EXPECT_EQ(v, 0.0);
}

// A crossing that waits for the ego steps out in the episode when the ego's front comes within
// its start distance, whatever the time; until then it stands at the kerb.
TEST(ScenarioStatic, ACrossingThatWaitsForTheEgoStepsOutAtItsDistance) {
  testing::TempDir dir;
  const BuiltScenario b = buildLibrary("occluded_pedestrian.yaml", dir);
  ASSERT_EQ(b.crossing_triggers.size(), 1u);
  const auto& trigger = b.crossing_triggers[0];
  EXPECT_NEAR(trigger.route_arc, 118.0, 0.05);
  EXPECT_DOUBLE_EQ(trigger.distance, 30.0);
  EXPECT_FALSE(std::isfinite(b.world.walkers[trigger.walker].start_time));
  PipelineConfig p;
  p.source = "gt_boxes";
  p.rasterizer = "boxes";
  p.classes = "vehicle_pedestrian";
  p.planner = (testing::projectRoot() / "configs/planners/stp3_closedloop.yaml").string();
  ClosedLoopParams params;
  params.replan_rate_hz = 2.0;
  const EpisodeResult r = runEpisode(b, PlanningStack(p), params, ScoringConfig{}, ExpertRun{b.route_length, {}});
  int stepped = -1;
  for (std::size_t k = 0; k < r.series.size(); ++k) {
    if (r.series[k].contains("steps_out")) {
      EXPECT_EQ(stepped, -1) << "once";
      stepped = static_cast<int>(k);
      EXPECT_EQ(r.series[k]["steps_out"][0], "pedestrian");
    }
  }
  ASSERT_GE(stepped, 1);
  const auto frontAt = [&](int k) { return r.steps[static_cast<std::size_t>(k)].progress_m + 30.0 + 0.5 * egoVehicle().length; };
  EXPECT_GE(frontAt(stepped), 118.0 - 30.0 - 0.5);
  EXPECT_LT(frontAt(stepped - 1), 118.0 - 30.0 + 0.5);
}

// The pedestrian's box, there in the oracle's observation, is dropped by the rig's view while the
// bus hides it, and kept once it has stepped into the lane.
TEST(ScenarioStatic, TheParkedBusHidesThePedestrianUntilItStepsOut) {
  testing::TempDir dir;
  const BuiltScenario b = buildLibrary("occluded_pedestrian.yaml", dir);
  ASSERT_TRUE(b.config.visibility && b.config.visibility->boxes);
  VisibilityParams vp = *b.config.visibility;
  vp.sensor_rig = (testing::projectRoot() / vp.sensor_rig).string();
  const VisibilityFilter filter(b.world, SensorRig::load(vp.sensor_rig), vp);
  const SumoLane& lane = lane0(b, "A0B0");
  const auto pedestrianSeen = [&](double t, bool filtered) {
    const PolylinePoint ego = pointAtArcLength(lane.shape, 95.0);  // 15 m behind the bus's rear
    std::vector<ActorState> parked;  // the bus as SUMO would report it
    ActorState bus;
    bus.id = "parked_bus";
    bus.type_id = "bus";
    bus.vehicle_class = "bus";
    bus.center = Eigen::Vector3d(b.parked[0].center.x(), b.parked[0].center.y(), 0);
    bus.yaw = b.parked[0].yaw;
    const VehicleTypeDims& dims = vehicleTypeDims().at("bus");
    bus.length = dims.length;
    bus.width = dims.width;
    bus.height = dims.height;
    parked.push_back(bus);
    std::vector<Walker> walkers = b.world.walkers;  // as the episode sets it off: at 7 s
    for (auto& w : walkers) w.start_time = w.id == "pedestrian" ? 7.0 : w.start_time;
    const auto shapes = sceneShapes(walkers, parked, t, "ego");
    EgoObservation eo{"occluded", 0, SE3(quaternionFromYaw(ego.heading), Eigen::Vector3d(ego.xy.x(), ego.xy.y(), 0)), {}, {}, {}};
    ObserveParams op;
    op.occupancy = false;
    Observation o = observe(b.world, b.map, shapes, eo, op);
    if (filtered) filter.apply(o, shapes);
    return std::any_of(o.gt_boxes.begin(), o.gt_boxes.end(), [](const Box3D& x) { return x.category.rfind("human.pedestrian", 0) == 0; });
  };
  EXPECT_TRUE(pedestrianSeen(7.0, false)) << "the oracle sees it behind the bus";
  EXPECT_FALSE(pedestrianSeen(7.0, true)) << "the rig does not";
  EXPECT_TRUE(pedestrianSeen(9.0, true)) << "in the lane, 2.8 m out from where it waited, it is seen";
}

TEST(ExpertCache, ReadsBackExactlyAndRecordsAgainForAnotherKeyOrADamagedFile) {
  testing::TempDir dir;
  const BuiltScenario b = buildLibrary("construction_zone.yaml", dir, "non_reactive");
  const auto cache = dir / "cache" / "construction_zone@31.expert.json";
  const ExpertRun first = cachedExpert(b, "k1", cache);
  ASSERT_TRUE(std::filesystem::is_regular_file(cache));
  ASSERT_FALSE(first.traffic.empty());
  EXPECT_GT(first.progress_m, 50.0);
  // Read back: the very same numbers (the JSON of both is equal, every double round-trips).
  const auto stamp = std::filesystem::last_write_time(cache);
  const ExpertRun again = cachedExpert(b, "k1", cache);
  EXPECT_EQ(std::filesystem::last_write_time(cache), stamp) << "a hit does not rewrite the file";
  EXPECT_EQ(expertJson(again).dump(), expertJson(first).dump());
  EXPECT_EQ(again.traffic[5][0].center.x(), first.traffic[5][0].center.x());
  // Another key (an edited scenario, another evaluation version) is recorded again.
  cachedExpert(b, "k2", cache);
  EXPECT_NE(readFileText(cache).find("\"k2\""), std::string::npos);
  // A damaged file is not trusted.
  testing::writeText(cache, "{\"key\": \"k2\", \"run\": {\"progress_m\": ");
  const ExpertRun repaired = cachedExpert(b, "k2", cache);
  EXPECT_EQ(expertJson(repaired).dump(), expertJson(first).dump());
}

}  // namespace
}  // namespace occloop
