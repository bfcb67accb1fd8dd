// Traffic lights, the non-reactive mode and driving-direction compliance in the closed loop: a red
// light stops the ego at the line (a planner that knows no lights sees a virtual wall) and
// running it is counted; non_reactive replays the expert's traffic exactly; driving against a
// lane's direction is measured.

#include "sim/closedloop/closed_loop_runner.hpp"
#include "sim/closedloop/traffic_signals.hpp"

#include <gtest/gtest.h>

#include <set>

#include <cmath>
#include <map>

#include "core/config/yaml_config.hpp"
#include "core/geometry/polyline.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

PipelineConfig plannerPipeline(const std::string& planner, const std::string& source = "gt_boxes",
                        const std::string& rasterizer = "boxes") {
  PipelineConfig p;
  p.source = source;
  p.rasterizer = rasterizer;
  p.classes = "vehicle_pedestrian";
  p.planner = (testing::projectRoot() / "configs/planners" / planner).string();
  return p;
}

BuiltScenario built(const std::string& file, const testing::TempDir& dir) {
  const auto path = testing::projectRoot() / "scenarios" / file;
  return buildScenario(loadScenario(path), path, dir / "work");
}

TEST(TrafficSignals, ProgrammeStateCyclesFromItsOffset) {
  TrafficLightProgramme p;
  p.phases = {{"r", 10}, {"GGr", 5}};
  EXPECT_EQ(p.stateAt(0, 3), "rrr");
  EXPECT_EQ(p.stateAt(9.9, 3), "rrr");
  EXPECT_EQ(p.stateAt(10, 3), "GGr");
  EXPECT_EQ(p.stateAt(15, 3), "rrr");  // the next cycle
  p.offset = 12;
  EXPECT_EQ(p.stateAt(0, 3), "GGr");
}

TEST(TrafficSignals, YellowIsAWallOnlyWhenTheEgoCanStop) {
  const TrafficSim::SignalAhead far{"B0", 4, 30.0, 'y'}, near{"B0", 4, 5.0, 'y'}, red{"B0", 4, 1.0, 'r'};
  EXPECT_TRUE(mustStopFor(far, 10.0, 3.0));    // 10^2 / 6 = 16.7 m < 30 m
  EXPECT_FALSE(mustStopFor(near, 10.0, 3.0));  // too late to stop: go on
  EXPECT_TRUE(mustStopFor(red, 10.0, 3.0));
  EXPECT_FALSE(mustStopFor({"B0", 4, 30.0, 'G'}, 10.0, 3.0));
}

TEST(TrafficSignals, TheWallStandsAtTheStopLineAcrossTheRoute) {
  const std::vector<Eigen::Vector2d> route = {{0, 0}, {200, 0}};
  const auto walls = stopWalls({{"B0", 0, 25.0, 'r'}}, route, /*front_arc_m=*/50.0, 8.0, 3.0);
  ASSERT_EQ(walls.size(), 1u);
  double min_x = INFINITY, max_x = -INFINITY, min_y = INFINITY, max_y = -INFINITY;
  for (const auto& p : walls[0]) {
    min_x = std::min(min_x, p.x()), max_x = std::max(max_x, p.x());
    min_y = std::min(min_y, p.y()), max_y = std::max(max_y, p.y());
  }
  EXPECT_NEAR(min_x, 74.0, 1e-9);  // 1 m before the stop line (the front's arc + the distance)
  EXPECT_GT(max_x, 77.0);
  EXPECT_LT(min_y, -1.5);
  EXPECT_GT(max_y, 1.5);
  EXPECT_TRUE(stopWalls({{"B0", 0, 25.0, 'G'}}, route, 50.0, 8.0, 3.0).empty());
}

TEST(TrafficSignals, PassingAStopLineAtRedIsAViolation) {
  std::map<std::string, char> state = {{"B0", 'r'}, {"C0", 'G'}};
  const auto now = [&](const std::string& tls, int) { return state.at(tls); };
  RedLightMonitor m;
  EXPECT_FALSE(m.update({{"B0", 4, 20.0, 'r'}, {"C0", 1, 220.0, 'G'}}, 100.0, now));  // lines at 120 and 320
  EXPECT_FALSE(m.update({{"B0", 4, 0.5, 'r'}, {"C0", 1, 200.5, 'G'}}, 119.5, now));
  // SUMO no longer lists B0 (the ego swerved off its route), but the front passed its line at red.
  EXPECT_TRUE(m.update({}, 121.0, now));
  EXPECT_FALSE(m.update({}, 125.0, now));  // counted once
  EXPECT_FALSE(m.update({}, 330.0, now));  // C0 passed at green
  EXPECT_EQ(m.violations(), 1);
  RedLightMonitor green;
  state["B0"] = 'G';
  EXPECT_FALSE(green.update({{"B0", 4, 1.0, 'r'}}, 100.0, now));
  EXPECT_FALSE(green.update({}, 102.0, now));  // it turned green before the ego reached the line
  EXPECT_EQ(green.violations(), 0);
}

TEST(TrafficSignals, MalformedProgrammesNameFileKeyAndValue) {
  testing::TempDir dir;
  const std::string head =
      "name: t\nnet: {generate: {kind: grid, grid_number: 3, grid_length: 100, lanes: 1, sidewalks: false, "
      "crossings: false}, junction_type: traffic_light}\nego: {route: [A0B0]}\n";
  const auto build = [&](const std::string& name, const std::string& lights) {
    testing::writeText(dir / name, head + lights);
    return buildScenario(loadScenario(dir / name), dir / name, dir / ("w" + name));
  };
  OCCLOOP_EXPECT_THROW_WITH(build("a.yaml", "traffic_lights: [{id: Q7, phases: [{state: r, duration: 5}]}]\n"),
                            ConfigError, "a.yaml", "traffic_lights[0].id", "Q7", "B0");
  OCCLOOP_EXPECT_THROW_WITH(build("b.yaml", "traffic_lights: [{id: B0, phases: [{state: rG, duration: 5}]}]\n"),
                            ConfigError, "b.yaml", "traffic_lights[0].phases[0].state", "rG", "6 links");
  OCCLOOP_EXPECT_THROW_WITH(build("c.yaml", "traffic_lights: [{id: B0, phases: [{state: r, duration: 0}]}]\n"),
                            ConfigError, "c.yaml", "traffic_lights[0].phases[0].duration");
  OCCLOOP_EXPECT_THROW_WITH(build("d.yaml", "traffic_lights: [{id: B0, phases: [{state: x, duration: 3}]}]\n"),
                            ConfigError, "d.yaml", "phases[0].state", "'x'");
}

// The ST-P3 planner knows nothing of lights: the wall stops it at the line (it spans the road, so
// the planner does not swerve round it into the oncoming lane), and it goes on at green. (Past the
// junction ST-P3 may drift into the oncoming lane: driving-direction compliance reports that.)
void expectStopsAtTheRedLight(const BuiltScenario& s, const PipelineConfig& p) {
  const PlanningStack stack(p);
  const EpisodeResult r = runEpisode(s, stack, ClosedLoopParams{}, ScoringConfig{}, ExpertRun{s.route_length, {}});
  EXPECT_EQ(r.metrics.red_light_violations, 0) << p.source;
  EXPECT_EQ(r.metrics.collisions_at_fault, 0) << p.source;
  bool stopped_at_line = false, walls = false;
  for (const auto& line : r.series) {
    walls = walls || line.contains("stop_wall");
    if (!line.contains("signal") || line["signal"]["tls"] != "B0") continue;
    const double distance = line["signal"]["distance"];
    if (line["signal"]["state"] == "r" && line["speed"].get<double>() < 0.3) {
      EXPECT_GT(distance, -0.01) << p.source;
      stopped_at_line = stopped_at_line || distance < 6.0;
    }
  }
  EXPECT_TRUE(walls) << p.source;
  EXPECT_TRUE(stopped_at_line) << p.source << ": the ego never stood within 6 m of the stop line at red";
  EXPECT_GT(r.metrics.progress_m, 200.0) << p.source << ": it did not go on at green";  // the line is ~175 m on
}

TEST(ClosedLoop, ARedLightStopsTheEgoAtTheLine) {
  testing::TempDir dir;
  const BuiltScenario s = built("red_light.yaml", dir);
  expectStopsAtTheRedLight(s, plannerPipeline("stp3_closedloop.yaml"));
  PipelineConfig occ = plannerPipeline("stp3_closedloop.yaml", "gt_occupancy", "occupancy");
  occ.classes = "full";
  expectStopsAtTheRedLight(s, occ);
}

TEST(ClosedLoop, ConstantVelocityRunsTheRedLightAndIsPenalized) {
  testing::TempDir dir;
  const BuiltScenario s = built("red_light.yaml", dir);
  const PlanningStack stack(plannerPipeline("constant_velocity.yaml"));
  const EpisodeResult r = runEpisode(s, stack, ClosedLoopParams{}, ScoringConfig{}, ExpertRun{s.route_length, {}});
  EXPECT_EQ(r.metrics.red_light_violations, 1);
  EXPECT_DOUBLE_EQ(r.metrics.multipliers.at("red_light"), 0.7);
}

// The expert (SUMO driving the ego's route) obeys the light too, and its traffic, replayed in a
// non_reactive episode, is exactly what the ego meets, step by step, whatever the ego does.
TEST(ClosedLoop, NonReactiveReplaysTheExpertsTrafficExactly) {
  testing::TempDir dir;
  const auto path = testing::projectRoot() / "scenarios/stopped_vehicle.yaml";
  ScenarioConfig cfg = loadScenario(path);
  cfg.mode = "non_reactive";
  ScenarioActor follower;
  follower.id = "follower";
  follower.edge = "A0B0";
  follower.position = 12.0;
  follower.speed = 9.0;
  cfg.actors.push_back(follower);
  const BuiltScenario s = buildScenario(cfg, path, dir / "work");
  const ExpertRun expert = recordExpert(s);
  ASSERT_EQ(expert.traffic.size(), static_cast<std::size_t>(std::lround(cfg.duration / 0.1)) + 1);
  const PlanningStack stack(plannerPipeline("constant_velocity.yaml"));
  ClosedLoopParams params;
  params.end_on_collision = false;
  const EpisodeResult r = runEpisode(s, stack, params, ScoringConfig{}, expert);
  ASSERT_FALSE(r.series.empty());
  int compared = 0;
  for (std::size_t k = 0; k < r.series.size(); ++k) {
    std::map<std::string, Eigen::Vector2d> recorded;
    for (const auto& a : expert.traffic[k + 1]) recorded[a.id] = a.center.head<2>();
    for (const auto& a : r.series[k]["actors"]) {
      ASSERT_TRUE(recorded.count(a["id"])) << a["id"] << " at step " << k;
      const Eigen::Vector2d at = recorded[a["id"]];
      // The body box of the series is the recorded actor's body (its centre, for a car).
      EXPECT_NEAR(a["body"][0].get<double>(), at.x(), 1e-9) << a["id"] << " at step " << k;
      EXPECT_NEAR(a["body"][1].get<double>(), at.y(), 1e-9) << a["id"] << " at step " << k;
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
  // The constant-velocity ego runs into the stopped car; the replayed follower does not react to it.
  EXPECT_GT(r.metrics.collisions_at_fault, 0);
}

TEST(DrivingDirection, AgainstTheLaneCountsOnTheLaneOnly) {
  SumoNet net;
  SumoEdge e;
  e.id = "east";
  SumoLane l;
  l.id = "east_0";
  l.shape = {{0, 0}, {100, 0}};
  e.lanes.push_back(l);
  net.edges.push_back(e);
  EXPECT_DOUBLE_EQ(wrongWayDistance(net, {50, 0.5}, {1.0, 0.0}), 0.0);
  EXPECT_DOUBLE_EQ(wrongWayDistance(net, {50, 0.5}, {-1.0, 0.0}), 1.0);
  EXPECT_DOUBLE_EQ(wrongWayDistance(net, {50, 5.0}, {-1.0, 0.0}), 0.0);  // off the lane
  EXPECT_DOUBLE_EQ(maxWrongWayInWindow({0, 1, 1, 1, 0, 0, 0.5}, 2), 2.0);
  EpisodeTrace t;
  for (int k = 0; k < 20; ++k) {
    t.steps.push_back({0.1 * k, {}, 0, 0, 14});
    t.wrong_way_m.push_back(k < 10 ? 0.8 : 0.0);  // 8 m against traffic within 1 s
    t.on_drivable.push_back(true);
    t.ttc.push_back(INFINITY);
  }
  EXPECT_DOUBLE_EQ(episodeMetrics(t, 0, 100, ScoringConfig{}, 2.588).multipliers.at("driving_direction_compliance"), 0.0);
  for (auto& w : t.wrong_way_m) w *= 0.5;  // 4 m
  EXPECT_DOUBLE_EQ(episodeMetrics(t, 0, 100, ScoringConfig{}, 2.588).multipliers.at("driving_direction_compliance"), 0.5);
}

// nuPlan's rule: inside a junction only the route's own connector counts, so crossing another
// movement's internal lane is not driving against traffic (the old rule counted it); an oncoming
// road's lane still counts, and so does the route's own lane driven backwards.
TEST(DrivingDirection, AJunctionCountsTheRoutesConnectorOnly) {
  SumoNet net;
  const auto edge = [&](const std::string& id, const std::string& function, std::vector<Eigen::Vector2d> shape) {
    SumoEdge e;
    e.id = id;
    e.function = function;
    SumoLane l;
    l.id = id + "_0";
    l.shape = std::move(shape);
    e.lanes.push_back(l);
    net.edges.push_back(e);
  };
  edge("in", "", {{0, 0}, {50, 0}});
  edge("out", "", {{60, 0}, {110, 0}});
  edge("back", "", {{110, 6.4}, {0, 6.4}});
  edge(":J_0", "internal", {{50, 0}, {60, 0}});      // in -> out
  edge(":J_1", "internal", {{60, 2.5}, {50, 2.5}});  // another movement, westward
  net.connections.push_back({"in", "out", ":J_0_0", 0, 0});
  const std::set<std::string> route = net.routeLaneIds({"in", "out"});
  EXPECT_EQ(route, (std::set<std::string>{"in_0", "out_0", ":J_0_0"}));
  EXPECT_DOUBLE_EQ(wrongWayDistance(net, {55, 0.5}, {1, 0}, &route), 0.0);   // on its connector
  EXPECT_DOUBLE_EQ(wrongWayDistance(net, {55, 2.2}, {1, 0}), 1.0);           // the old rule: the westward one
  EXPECT_DOUBLE_EQ(wrongWayDistance(net, {55, 2.2}, {1, 0}, &route), 0.0);   // not the route's: not counted
  EXPECT_DOUBLE_EQ(wrongWayDistance(net, {30, 6.4}, {1, 0}, &route), 1.0);   // the oncoming road
  EXPECT_DOUBLE_EQ(wrongWayDistance(net, {30, 0.0}, {-1, 0}, &route), 1.0);  // the route's lane backwards
}

// A junction's connector: the internal lanes from a lane of one edge to the next, chained where
// the junction is split (a left turn's waiting point), the one to the requested lane first.
TEST(SumoNet, ConnectorLanesFollowTheInternalLanesInDrivingOrder) {
  SumoNet net;
  const auto edge = [&](const std::string& id, int lanes) {
    SumoEdge e;
    e.id = id;
    e.function = id[0] == ':' ? "internal" : "";
    for (int i = 0; i < lanes; ++i) {
      SumoLane l;
      l.id = id + "_" + std::to_string(i);
      l.index = i;
      e.lanes.push_back(l);
    }
    net.edges.push_back(e);
  };
  edge("in", 2), edge("out", 2), edge(":J_0", 1), edge(":J_1", 1), edge(":J_2", 1);
  net.connections = {{"in", "out", ":J_0_0", 1, 0}, {":J_0", "out", ":J_1_0", 0, 0},
                     {":J_1", "out", "", 0, 0},    {"in", "out", ":J_2_0", 1, 1}};
  const auto ids = [](const std::vector<const SumoLane*>& lanes) {
    std::vector<std::string> out;
    for (const SumoLane* l : lanes) out.push_back(l->id);
    return out;
  };
  EXPECT_EQ(ids(net.connectorLanes("in", 1, "out", 0)), (std::vector<std::string>{":J_0_0", ":J_1_0"}));
  EXPECT_EQ(ids(net.connectorLanes("in", 1, "out", 1)), (std::vector<std::string>{":J_2_0"}));
  EXPECT_TRUE(net.connectorLanes("in", 0, "out", 0).empty());  // lane 0 has no connection to out
  EXPECT_TRUE(net.connectorLanes("out", 1, "in", 0).empty());
}

// Every point of a route's centre line lies on the drivable ground (0.5 m apart).
void expectDrivableAlong(const BuiltScenario& s) {
  const auto& line = s.route_centreline;
  for (double at = 0, length = polylineLength(line); at <= length; at += 0.5) {
    const Eigen::Vector2d p = pointAtArcLength(line, at).xy;
    ASSERT_TRUE(s.world.ground.isDrivable(p.x(), p.y())) << s.config.name << " at " << at << " m: (" << p.x() << ", " << p.y() << ")";
  }
}

bool passesThrough(const std::vector<Eigen::Vector2d>& line, const Eigen::Vector2d& p) {
  return std::any_of(line.begin(), line.end(), [&](const Eigen::Vector2d& q) { return (q - p).norm() < 1e-6; });
}

// The route's centre line turns through the junction on its connector (it used to run straight
// from one edge's end to the next edge's start, across the corner), from a lane that has one: on
// a right turn it stays on the drivable ground and is longer than the chord; on SUMO's cross net
// the left turn from 1si to 4o is made from 1si's left-turn lane (index 2; the scenario's lane 0
// turns right only), which 1fi's connector reaches.
TEST(Scenario, TheRouteCentrelineTurnsThroughTheJunctionsConnector) {
  testing::TempDir dir;
  const BuiltScenario right = built("right_turn_cyclist.yaml", dir);
  expectDrivableAlong(right);
  const SumoLane& in = right.net.edge("A1B1")->lanes.front();
  const SumoLane& out = right.net.edge("B1B0")->lanes.front();
  EXPECT_GT(polylineLength(right.route_centreline),
            polylineLength(in.shape) + polylineLength(out.shape) + (in.shape.back() - out.shape.front()).norm());

  testing::TempDir dir2;
  const BuiltScenario left = built("four_way_left.yaml", dir2);
  expectDrivableAlong(left);
  for (const char* lane : {"1si_2", ":m1_1_2", ":0_8_0", ":0_14_0"}) {
    const SumoEdge* e = left.net.edge(std::string(lane).substr(0, std::string(lane).rfind('_')));
    ASSERT_NE(e, nullptr) << lane;
    const auto l = std::find_if(e->lanes.begin(), e->lanes.end(), [&](const SumoLane& x) { return x.id == lane; });
    ASSERT_NE(l, e->lanes.end()) << lane;
    EXPECT_TRUE(passesThrough(left.route_centreline, l->shape.back())) << lane;
  }
  EXPECT_FALSE(passesThrough(left.route_centreline, left.net.edge("1si")->lanes.front().shape.back()));  // 1si_0
}

// Comfort: a braking onset from 0 to -3 m/s^2 within one 0.1 s step is a 30 m/s^3 jerk step by
// step (the raw convention fails it), but nuPlan's smoothing over 0.8 s and 1.5 s windows sees
// 3 / 1.5 = 2 m/s^3 at most, within its 4.13 (the nuplan convention passes it); a hard jerk
// held for a second fails both.
TEST(ClosedLoopMetrics, ComfortConventionsSmoothOrNot) {
  const auto episode = [](double jerk_time_s) {
    EpisodeTrace t;
    for (int k = 0; k < 60; ++k) {
      StepState s;
      s.t = 0.1 * k;
      const double t_on = 2.0;
      s.ego.acceleration = s.t < t_on ? 0.0 : -3.0 * std::min(1.0, (s.t - t_on + 0.1) / jerk_time_s);
      s.ego.speed = 14.0;
      s.speed_limit = 14;
      t.steps.push_back(s);
      t.on_drivable.push_back(true);
      t.ttc.push_back(INFINITY);
      t.wrong_way_m.push_back(0.0);
    }
    return t;
  };
  ScoringConfig nuplan, raw;
  raw.comfort_convention = "raw";
  const EpisodeTrace sudden = episode(0.1);
  EXPECT_FALSE(episodeMetrics(sudden, 0, 100, raw, 2.588).comfortable);
  const EpisodeMetrics smoothed = episodeMetrics(sudden, 0, 100, nuplan, 2.588);
  EXPECT_TRUE(smoothed.comfortable) << smoothed.max_abs_jerk;
  EXPECT_LT(smoothed.max_abs_jerk, 4.13);
  EXPECT_GT(smoothed.max_abs_jerk, 1.0);
  // -3 m/s^2 reached, and beyond the bound -4.05 at -5 m/s^2 held: both fail.
  EpisodeTrace hard = episode(0.1);
  for (auto& s : hard.steps) s.ego.acceleration *= 5.0 / 3.0;
  EXPECT_FALSE(episodeMetrics(hard, 0, 100, nuplan, 2.588).comfortable);
  EXPECT_FALSE(episodeMetrics(hard, 0, 100, raw, 2.588).comfortable);
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

// Latency: each replan sees the world and the ego as they were k steps ago; the plan starts from the
// pose it was made for, and the episode changes. (Half a second late, this ST-P3 ego touches the
// stopped car at about 1.3 m/s at the end: latency is a failure mode worth a scenario of its own.)
TEST(ClosedLoop, ALateObservationIsTheWorldOfKStepsAgo) {
  testing::TempDir dir;
  const BuiltScenario s = built("stopped_vehicle.yaml", dir);
  const PlanningStack stack(plannerPipeline("stp3_closedloop.yaml"));
  ClosedLoopParams late;
  late.latency_steps = 5;
  const EpisodeResult now = runEpisode(s, stack, ClosedLoopParams{}, ScoringConfig{}, ExpertRun{s.route_length, {}});
  const EpisodeResult r = runEpisode(s, stack, late, ScoringConfig{}, ExpertRun{s.route_length, {}});
  int late_lines = 0;
  for (const auto& line : r.series) {
    if (!line.contains("observed_t") || line["t"].get<double>() < 0.65) continue;  // 0.5 s of history first
    EXPECT_NEAR(line["t"].get<double>() - 0.1 - line["observed_t"].get<double>(), 0.5, 1e-9);
    ++late_lines;
  }
  EXPECT_GT(late_lines, 100);
  for (const auto& line : now.series) EXPECT_FALSE(line.contains("observed_t"));
  EXPECT_NE(r.steps.back().progress_m, now.steps.back().progress_m);
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

// Sensing range: beyond it the observed occupancy is free; within it, the full voxelization.
TEST(Observe, OccupancyBeyondTheSensingRangeIsFree) {
  testing::TempDir dir;
  const BuiltScenario s = built("protruding_load.yaml", dir);
  EgoObservation eo;
  eo.scene = "t";
  eo.world_from_ego = SE3(quaternionFromYaw(0.3), Eigen::Vector3d(s.route_centreline[0].x(), s.route_centreline[0].y(), 0));
  ObserveParams full, near;
  near.occupancy_range_m = 20.0;
  const Observation a = observe(s.world, s.map, {}, eo, full), b = observe(s.world, s.map, {}, eo, near);
  const OccupancyVolume &va = *a.gt_occupancy, &vb = *b.gt_occupancy;
  const VoxelGridSpec& spec = va.spec();
  int inside = 0, cleared = 0;
  for (std::int64_t i = 0; i < spec.numVoxels(); ++i) {
    const bool within = spec.centerOf(spec.unflatten(i)).head<2>().norm() <= 20.0;
    if (within) {
      ASSERT_EQ(va.labels()[i], vb.labels()[i]) << i;
      inside += va.isOccupied(i) ? 1 : 0;
    } else {
      ASSERT_FALSE(vb.isOccupied(i)) << i;
      cleared += va.isOccupied(i) ? 1 : 0;
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(cleared, 100);
}

// A noisy row in the closed loop: its draws are seeded (scenario, seed, step), so the same
// scenario gives the same episode, and the noise changes what the ego does.
TEST(ClosedLoop, NoisyRowsAreSeededAndChangeTheEpisode) {
  testing::TempDir dir;
  const BuiltScenario s = built("grid_traffic.yaml", dir);
  PipelineConfig noisy = plannerPipeline("stp3_closedloop.yaml");
  noisy.noise.drop = 0.5;
  noisy.noise.position_sigma_m = 1.0;
  ClosedLoopParams p;
  p.end_on_collision = false;
  const auto run = [&](const PipelineConfig& c) {
    const PlanningStack stack(c);
    return runEpisode(s, stack, p, ScoringConfig{}, ExpertRun{s.route_length, {}});
  };
  const EpisodeResult a = run(noisy), b = run(noisy), clean = run(plannerPipeline("stp3_closedloop.yaml"));
  ASSERT_EQ(a.series.size(), b.series.size());
  for (std::size_t k = 0; k < a.series.size(); ++k) ASSERT_EQ(a.series[k].dump(), b.series[k].dump()) << k;
  bool differs = a.series.size() != clean.series.size();
  for (std::size_t k = 0; !differs && k < a.series.size(); ++k) differs = a.series[k]["plan"] != clean.series[k]["plan"];
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace occloop
