// The closed loop on small scenarios: the ego stops for a vehicle stopped in its lane; boxes hit a
// protruding load that the exact occupancy avoids; the same scenario gives the same episode;
// malformed scenarios name the file and key.

#include "sim/closedloop/closed_loop_experiment.hpp"
#include "sim/closedloop/closed_loop_runner.hpp"
#include "sim/closedloop/episode_plots.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/config/yaml_config.hpp"
#include "perception/occnet/occnet_source.hpp"
#include "tests/perception/occnet_test_model.hpp"
#include "tests/sim/short_scenario.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

PipelineConfig pipeline(const std::string& source, const std::string& rasterizer, const std::string& classes) {
  PipelineConfig p;
  p.source = source;
  p.rasterizer = rasterizer;
  p.classes = classes;
  p.planner = (testing::projectRoot() / "configs/planners/stp3_closedloop.yaml").string();
  return p;
}

struct Episode {
  BuiltScenario scenario;
  EpisodeResult result;
};

Episode runScenario(const std::string& file, const PipelineConfig& p, const testing::TempDir& dir,
                    const ClosedLoopParams& params = {}) {
  const auto path = testing::projectRoot() / "scenarios" / file;
  Episode run{buildScenario(loadScenario(path), path, dir / "work"), {}};
  const PlanningStack stack(p);
  run.result = runEpisode(run.scenario, stack, params, ScoringConfig{}, ExpertRun{run.scenario.route_length, {}});
  return run;
}

TEST(ClosedLoop, TheEgoStopsForAVehicleStoppedInItsLane) {
  testing::TempDir dir;
  const Episode run = runScenario("stopped_vehicle.yaml", pipeline("gt_boxes", "boxes", "vehicle_pedestrian"), dir);
  const EpisodeResult& r = run.result;
  ASSERT_FALSE(r.steps.empty());
  EXPECT_EQ(r.metrics.collisions_at_fault, 0) << r.end_reason;
  EXPECT_LT(r.steps.back().ego.speed, 0.5);
  // It stopped behind the car (the car's rear at 140 - 2.3 m along the lane), not far before it.
  const double ego_front = r.steps.back().progress_m + 30.0 + 0.5 * egoVehicle().length;
  EXPECT_LT(ego_front, 140.0 - 2.3);
  EXPECT_GT(ego_front, 140.0 - 2.3 - 15.0);
  EXPECT_GT(r.metrics.progress_m, 80.0);
  EXPECT_EQ(r.series.size(), r.steps.size());
  EXPECT_GT(r.stage_ms.at("plan"), 0.0);
}

// The scenario of the framework's purpose: the annotated box of a parked truck is off the road, but
// the pipes it carries reach into the ego's path: boxes drive into them, the exact occupancy (full
// classes) does not.
TEST(ClosedLoop, BoxesHitAProtrudingLoadThatOccupancyAvoids) {
  testing::TempDir box_dir, occ_dir;
  const Episode boxes = runScenario("protruding_load.yaml", pipeline("gt_boxes", "boxes", "vehicle_pedestrian"), box_dir);
  const Episode occ = runScenario("protruding_load.yaml", pipeline("gt_occupancy", "occupancy", "full"), occ_dir);
  ASSERT_EQ(boxes.result.metrics.collisions_at_fault, 1) << boxes.result.end_reason;
  EXPECT_EQ(boxes.result.collisions[0].object, "pipe_truck");
  EXPECT_FALSE(boxes.result.collisions[0].inside_box);  // the pipes, not the body
  EXPECT_EQ(boxes.result.metrics.at_fault_outside_box, 1);
  EXPECT_EQ(boxes.result.metrics.multipliers.at("no_at_fault_collision"), 0.0);
  EXPECT_EQ(boxes.result.metrics.score, 0.0);
  EXPECT_EQ(occ.result.metrics.collisions_at_fault, 0) << occ.result.end_reason;
  EXPECT_GT(occ.result.metrics.progress_m, 150.0 - 30.0);  // it went around the pipes, past the truck
  EXPECT_GT(occ.result.metrics.score, 0.0);
}

// Past the red light's junction ST-P3's closed-loop variant drifts into the oncoming lane (nuPlan's
// driving direction: more than 2 m against traffic within a second) and leaves the route's lane;
// the lane-keeping variant (route tracking, wrong side, consistency, stopping) stays in its lane,
// stops at the wall softly enough for nuPlan's comfort bounds and goes on at green.
TEST(ClosedLoop, TheLaneKeepingVariantKeepsTheLaneThatTheClosedLoopVariantLeaves) {
  testing::TempDir before_dir, after_dir;
  PipelineConfig lane_keeping = pipeline("gt_boxes", "boxes", "vehicle_pedestrian");
  lane_keeping.planner = (testing::projectRoot() / "configs/planners/stp3_lanekeeping.yaml").string();
  const Episode before = runScenario("red_light.yaml", pipeline("gt_boxes", "boxes", "vehicle_pedestrian"), before_dir);
  const Episode after = runScenario("red_light.yaml", lane_keeping, after_dir);
  const auto maxLateral = [](const EpisodeResult& r) {
    double m = 0;
    for (const auto& s : r.steps) m = std::max(m, std::abs(s.lateral_offset_m));
    return m;
  };
  EXPECT_GT(before.result.metrics.max_wrong_way_m, 2.0);
  EXPECT_GT(maxLateral(before.result), 1.5);
  EXPECT_EQ(after.result.metrics.max_wrong_way_m, 0.0);
  EXPECT_LT(maxLateral(after.result), 1.0);
  EXPECT_TRUE(after.result.metrics.drivable_compliant);
  EXPECT_TRUE(after.result.metrics.comfortable);
  EXPECT_EQ(after.result.metrics.red_light_violations, 0);
  EXPECT_GT(after.result.metrics.progress_m, 0.8 * before.result.metrics.progress_m);  // it went on at green
}

// Replanning at 2 Hz: the controller tracks each plan for 0.5 s; the ego still stops in time.
TEST(ClosedLoop, ReplanningAt2HzStillStopsForTheStoppedVehicle) {
  testing::TempDir dir;
  ClosedLoopParams params;
  params.replan_rate_hz = 2.0;
  const EpisodeResult r =
      runScenario("stopped_vehicle.yaml", pipeline("gt_boxes", "boxes", "vehicle_pedestrian"), dir, params).result;
  int replans = 0;
  for (const auto& line : r.series) replans += line.contains("plan") ? 1 : 0;
  EXPECT_EQ(replans, static_cast<int>((r.series.size() + 4) / 5));  // every fifth 0.1 s step
  EXPECT_EQ(r.metrics.collisions_at_fault, 0) << r.end_reason;
  EXPECT_LT(r.steps.back().ego.speed, 0.5);
}

// The visibility option: every replan reports what the rig could not see, and in a town of
// buildings some boxes are hidden (the filter itself is tested on hand-built scenes).
TEST(ClosedLoop, AVisibilityFilteredObservationDropsHiddenBoxes) {
  testing::TempDir dir;
  ClosedLoopParams params;
  params.replan_rate_hz = 2.0;
  params.visibility.boxes = true;
  params.visibility.sensor_rig = (testing::projectRoot() / "configs/sensors/nuscenes_rig.yaml").string();
  const EpisodeResult r =
      runScenario("grid_traffic.yaml", pipeline("gt_boxes", "boxes", "vehicle_pedestrian"), dir, params).result;
  int replans = 0, hidden = 0;
  for (const auto& line : r.series) {
    if (!line.contains("plan")) continue;
    ++replans;
    ASSERT_TRUE(line.contains("unseen")) << line.dump();
    hidden += line["unseen"]["boxes"].get<int>();
  }
  EXPECT_GT(replans, 10);
  EXPECT_GT(hidden, 0);
  EXPECT_GT(r.stage_ms.at("visibility"), 0.0);
}

// Reactive traffic: a SUMO car following the ego brakes behind it when the ego stops, and never
// overlaps it (a rear-end contact would be recorded as a collision the ego is not at fault for).
TEST(ClosedLoop, ASumoFollowerBrakesBehindTheStoppingEgo) {
  testing::TempDir dir;
  auto cfg = loadScenario(testing::projectRoot() / "scenarios/stopped_vehicle.yaml");
  ScenarioActor follower;
  follower.id = "follower";
  follower.edge = "A0B0";
  follower.position = 12.0;  // its front 12 m along the lane, 15 m behind the ego's
  follower.speed = 9.0;
  cfg.actors.push_back(follower);
  const BuiltScenario built = buildScenario(cfg, testing::projectRoot() / "scenarios/stopped_vehicle.yaml", dir / "work");
  const PlanningStack stack(pipeline("gt_boxes", "boxes", "vehicle_pedestrian"));
  const EpisodeResult r = runEpisode(built, stack, ClosedLoopParams{}, ScoringConfig{}, ExpertRun{built.route_length, {}});
  for (const auto& c : r.collisions) ADD_FAILURE() << c.object << " at " << c.t << " s, at fault " << c.at_fault << ", ego " << c.ego_speed;
  EXPECT_LT(r.steps.back().ego.speed, 0.5);
  // The nearest actor at the end is within a few metres: the follower closed up behind the ego.
  ASSERT_TRUE(r.series.back().contains("nearest_actor_m"));
  EXPECT_LT(r.series.back()["nearest_actor_m"].get<double>(), 8.0);
  EXPECT_GT(r.series.back()["nearest_actor_m"].get<double>(), 0.0);
}

TEST(ClosedLoop, TheSameScenarioGivesTheSameEpisode) {
  testing::TempDir a, b;
  const PipelineConfig p = pipeline("gt_boxes", "boxes", "vehicle_pedestrian");
  const Episode first = runScenario("stopped_vehicle.yaml", p, a), second = runScenario("stopped_vehicle.yaml", p, b);
  ASSERT_EQ(first.result.series.size(), second.result.series.size());
  for (std::size_t k = 0; k < first.result.series.size(); ++k) {
    ASSERT_EQ(first.result.series[k].dump(), second.result.series[k].dump()) << "step " << k;
  }
}

TEST(ClosedLoop, MalformedScenariosNameFileAndKey) {
  testing::TempDir dir;
  const auto write = [&](const std::string& name, const std::string& text) {
    testing::writeText(dir / name, text);
    return dir / name;
  };
  const std::string net = "net: {generate: {kind: grid, grid_number: 2, grid_length: 100, lanes: 1, sidewalks: false, crossings: false}}\n";
  OCCLOOP_EXPECT_THROW_WITH(loadScenario(write("a.yaml", "name: a\n" + net + "ego: {route: [A0B0]}\nspeed: 3\n")), ConfigError,
                            "a.yaml:4", "unknown key 'speed'");
  OCCLOOP_EXPECT_THROW_WITH(loadScenario(write("b.yaml", "name: b\n" + net + "ego: {route: [A0B0]}\nmode: replay\n")),
                            ConfigError, "b.yaml:4", "mode");
  const auto c = write("c.yaml", "name: c\n" + net + "ego: {route: [A0B0, Z9Z9]}\n");
  OCCLOOP_EXPECT_THROW_WITH(buildScenario(loadScenario(c), c, dir / "wc"), ConfigError, "c.yaml", "ego.route[1]", "Z9Z9");
  const auto d = write("d.yaml", "name: d\n" + net + "ego: {route: [A0B0]}\nactors: [{id: x, edge: A0B0, position: 500}]\n");
  OCCLOOP_EXPECT_THROW_WITH(buildScenario(loadScenario(d), d, dir / "wd"), ConfigError, "d.yaml", "actors[0].position",
                            "500");
  const auto e = write("e.yaml", "name: e\n" + net + "ego: {route: [A0B0]}\nactors: [{id: x, type: tank, edge: A0B0}]\n");
  OCCLOOP_EXPECT_THROW_WITH(buildScenario(loadScenario(e), e, dir / "we"), ConfigError, "e.yaml", "actors[0].type",
                            "tank", "truck_pipes");
}

// Every registered part runs through the loop on a short straight road with one car ahead.
const std::vector<std::string> kRigChannels = {"CAM_FRONT", "CAM_FRONT_RIGHT", "CAM_FRONT_LEFT",
                                               "CAM_BACK",  "CAM_BACK_LEFT",   "CAM_BACK_RIGHT"};

using testing::shortScenario;

void expectEpisodeRuns(const EpisodeResult& r, const std::string& what) {
  ASSERT_EQ(r.steps.size(), 30u) << what;
  for (const auto& st : r.steps) {
    ASSERT_TRUE(std::isfinite(st.ego.x) && std::isfinite(st.ego.y) && std::isfinite(st.ego.speed)) << what;
  }
  EXPECT_GT(r.metrics.progress_m, 1.0) << what;
}

// Contract: every registered planner drives through the loop.
TEST(ClosedLoopContract, EveryPlannerDrives) {
  testing::TempDir dir;
  const BuiltScenario s = shortScenario(dir);
  registerBuiltinPlanners();
  for (const auto& name : plannerRegistry().names()) {
    testing::writeText(dir / (name + ".yaml"), "planner: " + name + "\n");
    PipelineConfig p = pipeline("gt_boxes", "boxes", "vehicle_pedestrian");
    p.planner = (dir / (name + ".yaml")).string();
    const PlanningStack stack(p);
    if (makePlanner(name)->needsExpertFuture()) {  // a SUMO scenario has no log to drive
      EXPECT_NE(stack.missing().find("logged future"), std::string::npos) << name << ": " << stack.missing();
      continue;
    }
    ASSERT_TRUE(stack.available()) << name << ": " << stack.missing();
    expectEpisodeRuns(runEpisode(s, stack, ClosedLoopParams{}, ScoringConfig{}, ExpertRun{s.route_length, {}}), name);
  }
}

// Contract: every registered perception source runs in the loop, except those that read files keyed
// by log sample tokens (predictions), which exist for logs only.
TEST(ClosedLoopContract, EverySourceRunsOrIsForLogsOnly) {
  testing::TempDir dir;
  const BuiltScenario s = shortScenario(dir);
  const std::map<std::string, std::pair<std::string, std::string>> representation = {
      {"gt_boxes", {"boxes", "vehicle_pedestrian"}},
      {"gt_occupancy", {"occupancy", "full"}},
      {"gt_segmentation", {"segmentation", "vehicle_pedestrian"}},
      {"gt_segmentation_occupancy", {"segmentation", "vehicle_pedestrian"}},
      {"occnet", {"occupancy", "full"}}};
  const std::set<std::string> logs_only = {"pred_boxes", "pred_occupancy", "pred_segmentation"};
  // The OccNet source on the rig's six cameras, rendered from the world at the model's input size.
  registerOccNetSource();
  std::map<std::string, SourceOptions> options;
  options["occnet"].path = testing_occnet::saveTinySourceModel(dir / "occnet" / "model.pt", kRigChannels).string();
  for (const auto& name : perceptionSourceNames()) {
    if (logs_only.count(name)) continue;
    const auto r = representation.find(name);
    ASSERT_NE(r, representation.end()) << "source '" << name << "': give it a representation here or list it as logs-only";
    PipelineConfig p = pipeline(name, r->second.first, r->second.second);
    p.source_options = options[name];
    const PlanningStack stack(p);
    ASSERT_TRUE(stack.available()) << name << ": " << stack.missing();
    const EpisodeResult result = runEpisode(s, stack, ClosedLoopParams{}, ScoringConfig{}, ExpertRun{s.route_length, {}});
    expectEpisodeRuns(result, name);
    EXPECT_EQ(result.stage_ms.count("cameras"), stack.readsCameras() ? 1u : 0u) << name;  // rendered only when read
  }
  // A source that reads predictions by sample token has nothing to read in the closed loop.
  PipelineConfig pred = pipeline("pred_boxes", "boxes", "vehicle_pedestrian");
  pred.source_options.path = (dir / "absent.json").string();
  EXPECT_FALSE(PlanningStack(pred).available());
}

// A scripted actor's type that the random traffic does not draw is still known to SUMO.
TEST(ClosedLoop, ScriptedActorsMayUseTypesOutsideTheTrafficMix) {
  testing::TempDir dir;
  testing::writeText(dir / "mixed.yaml",
                     "name: mixed\nseed: 2\nduration: 3\n"
                     "net: {generate: {kind: grid, grid_number: 2, grid_length: 150, lanes: 1, sidewalks: false, crossings: false}}\n"
                     "random_trips: {end: 30, vehicle_period: 3, pedestrians: false, vehicle_mix: {car: 1.0}}\n"
                     "world: {construction_zones_per_km: 0, walkers_per_km: 0}\n"
                     "actors: [{id: crane, type: construction_crane, edge: B0A0, lane: 0, position: 60, speed: 0, stop_at: 0}]\n"
                     "ego: {route: [A0B0], position: 20, speed: 5}\n");
  const BuiltScenario s = buildScenario(loadScenario(dir / "mixed.yaml"), dir / "mixed.yaml", dir / "work");
  const bool own_types = std::any_of(s.files.additional.begin(), s.files.additional.end(), [](const auto& f) {
    return f.filename() == "traffic.actors.add.xml";
  });
  EXPECT_TRUE(own_types);
  const PlanningStack stack(pipeline("gt_boxes", "boxes", "vehicle_pedestrian"));
  // SUMO refuses a vehicle of an unknown type when it is added: the episode would throw.
  const EpisodeResult r = runEpisode(s, stack, ClosedLoopParams{}, ScoringConfig{}, ExpertRun{s.route_length, {}});
  ASSERT_EQ(r.steps.size(), 30u);
}

// A scenario named "short" on a 2 x 2 grid without traffic; `head` gives its seed(s) and duration.
void writeShortScenario(const std::filesystem::path& file, const std::string& head) {
  testing::writeText(file, "name: short\n" + head +
                               "net: {generate: {kind: grid, grid_number: 2, grid_length: 120, lanes: 1, sidewalks: false, "
                               "crossings: false}}\n"
                               "world: {construction_zones_per_km: 0, walkers_per_km: 0}\n"
                               "ego: {route: [A0B0], position: 10, speed: 5}\n");
}

// The experiment: a results folder like the open loop's; a rerun computes nothing again; --row and
// --scenario narrow it.
TEST(ClosedLoopExperiment, WritesResultsResumesAndNarrows) {
  testing::TempDir dir;
  const auto root = testing::projectRoot();
  writeShortScenario(dir / "short.yaml", "seed: 2\nduration: 4\n");
  const std::string planner = (root / "configs/planners/stp3_closedloop.yaml").string();
  testing::writeText(dir / "exp.yaml",
                     "rows:\n  - {name: boxes, source: gt_boxes, rasterizer: boxes, planner: " + planner + "}\n"
                     "  - {name: cv, source: gt_boxes, rasterizer: boxes, planner: " +
                         (root / "configs/planners/constant_velocity.yaml").string() + "}\n"
                     "scenarios: [short.yaml]\nscoring: " + (root / "configs/scoring/nuplan_closedloop.yaml").string() +
                         "\nbootstrap: 10\n");
  const auto rows = runClosedLoop(dir / "exp.yaml", dir / "out");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].episodes, 1);
  EXPECT_GT(rows[0].score.mean, 0.0);
  for (const char* f : {"results.jsonl", "summary.json", "summary.md", "config.resolved.yaml", "run_info.yaml",
                        "scenarios/short.resolved.yaml", "episodes/short/boxes.jsonl"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  }
  const std::string series = testing::readText(dir / "out/episodes/short/boxes.jsonl");
  EXPECT_GE(std::count(series.begin(), series.end(), '\n'), 39);  // a line per 0.1 s step
  const auto png = dir / "out/episodes/short/boxes.png";
  ASSERT_TRUE(std::filesystem::exists(png));
  std::filesystem::remove(png);
  EXPECT_EQ(renderEpisodes(dir / "out"), 2);  // redrawn from the stored series, both rows
  EXPECT_TRUE(std::filesystem::exists(png));
  const std::string results = testing::readText(dir / "out/results.jsonl");
  EXPECT_EQ(std::count(results.begin(), results.end(), '\n'), 2);
  runClosedLoop(dir / "exp.yaml", dir / "out");
  EXPECT_EQ(testing::readText(dir / "out/results.jsonl"), results);  // nothing computed again
  ClosedLoopSelection only_cv;
  only_cv.row = "cv";
  const auto one = runClosedLoop(dir / "exp.yaml", dir / "out_cv", only_cv);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].name, "cv");
  ClosedLoopSelection unknown;
  unknown.row = "nope";
  OCCLOOP_EXPECT_THROW_WITH(runClosedLoop(dir / "exp.yaml", dir / "out_x", unknown), ConfigError, "no row labelled 'nope'");
}

// A scenario with a list of seeds is an episode per seed, each in its own folder; `paired` pairs the
// rows it names (and refuses a label that is no row's).
TEST(ClosedLoopExperiment, EachSeedOfAScenarioIsAnEpisodeAndPairedNamesTheReference) {
  testing::TempDir dir;
  const auto root = testing::projectRoot();
  writeShortScenario(dir / "short.yaml", "seed: 2\nseeds: [2, 3]\nduration: 3\n");
  const std::string rows = "rows:\n  - {name: cv, source: gt_boxes, rasterizer: boxes, planner: " +
                           (root / "configs/planners/constant_velocity.yaml").string() + "}\n"
                           "  - {name: stop, source: gt_boxes, rasterizer: boxes, planner: " +
                           (root / "configs/planners/stop.yaml").string() + "}\n";
  const std::string rest = "scenarios: [short.yaml]\nscoring: " + (root / "configs/scoring/nuplan_closedloop.yaml").string() +
                           "\nbootstrap: 10\n";
  testing::writeText(dir / "exp.yaml", rows + rest + "paired: [{row: cv, versus: stop}]\n");
  const auto summary = runClosedLoop(dir / "exp.yaml", dir / "out");
  ASSERT_EQ(summary.size(), 2u);
  EXPECT_EQ(summary[0].episodes, 2);
  EXPECT_TRUE(std::filesystem::exists(dir / "out/episodes/short@2/cv.jsonl"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out/episodes/short@3/cv.jsonl"));
  const auto comparison = nlohmann::json::parse(testing::readText(dir / "out/comparison.json"));
  ASSERT_EQ(comparison["paired"].size(), 1u);
  EXPECT_EQ(comparison["paired"][0]["row"], "cv");
  EXPECT_EQ(comparison["paired"][0]["versus"], "stop");
  testing::writeText(dir / "bad.yaml", rows + rest + "paired: [{row: cv, versus: boxes}]\n");
  OCCLOOP_EXPECT_THROW_WITH(runClosedLoop(dir / "bad.yaml", dir / "out_bad"), ConfigError, "bad.yaml", "paired", "'boxes'");
}

}  // namespace
}  // namespace occloop
