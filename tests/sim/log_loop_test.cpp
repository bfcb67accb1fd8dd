// nuPlan's non-reactive closed loop on logs: the logged future driven with perfect tracking
// reproduces the logged ego path with a progress ratio of 1; the experiment runs rows on a
// synthetic set and says why a row cannot drive there; a log of one key frame is refused.

#include "sim/closedloop/log_episode.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <nlohmann/json.hpp>

#include "core/config/yaml_config.hpp"
#include "perception/metrics/detection_io.hpp"
#include "sim/closedloop/closed_loop_experiment.hpp"
#include "sim/closedloop/closed_loop_runner.hpp"
#include "sim/openloop/openloop_experiment.hpp"
#include "sim/synth/synth_logs.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

// The tiny synthetic set (2 scenes of 3 s, 7 key frames each), made once for the file's tests.
const std::filesystem::path& tinySet() {
  static testing::TempDir dir;
  static const std::filesystem::path root = [] {
    const auto synth = loadYamlFile<SynthConfig>(testing::projectRoot() / "configs/synth/tiny.yaml");
    generateSynthLogs(synth, dir / "data", testing::projectRoot());
    return dir / "data";
  }();
  return root;
}

PipelineConfig boxesWith(const std::string& planner) {
  PipelineConfig p;
  p.planner = (testing::projectRoot() / "configs/planners" / planner).string();
  return p;
}

TEST(LogLoop, TheLoggedFutureWithPerfectTrackingDrivesTheLoggedPath) {
  const auto ds = nuscenes::Dataset::load(tinySet(), "v1.0-synth");
  const LoggedScene scene(ds, ds.tables().scene.front());
  const LogWindow w = scene.windows(0).front();
  EXPECT_NEAR(w.duration_s, 3.0, 1e-6);
  const EpisodeSetting setting = scene.setting(w);
  const PlanningStack stack(boxesWith("log_future.yaml"), LoopProvides{true, true});
  ASSERT_TRUE(stack.available()) << stack.missing();
  ClosedLoopParams params;
  params.controller = "perfect_tracking";
  params.replan_rate_hz = 2.0;
  TrafficContext context;
  context.tracks = &scene.tracks();
  context.ego_start = scene.egoStateAt(0.0);
  const auto traffic = makeTrafficBackend("log_replay", context);
  LogObservations observations(scene, w, params.box_range_m, Horizon{});
  const EpisodeResult r = runEpisode(setting, *traffic, observations, stack, params, ScoringConfig{}, scene.expertProgress(w));
  ASSERT_EQ(r.steps.size(), 30u) << r.end_reason;
  // Within 5 cm of the logged ego at every step: the plan's poses are the log's, 0.5 s apart, and
  // perfect tracking puts the ego on their linear interpolation, as the log's own poses are.
  double worst = 0.0;
  for (const auto& st : r.steps) {
    const Eigen::Vector3d logged = scene.egoPoseAt(st.t).translation();
    worst = std::max(worst, std::hypot(st.ego.x - logged.x(), st.ego.y - logged.y()));
  }
  EXPECT_LT(worst, 0.05);
  EXPECT_GT(scene.expertProgress(w), 5.0) << "the logged ego drives";
  EXPECT_NEAR(r.metrics.progress_ratio, 1.0, 0.02);
  EXPECT_EQ(r.metrics.collisions_at_fault, 0);
  EXPECT_TRUE(r.metrics.drivable_compliant) << "the logged path lies on the map's drivable area";
}

// Occupied voxels whose centres lie inside `box` (global frame) and not inside `except`.
int occupiedInside(const LogOccupancy::Frame& f, const Box3D& box, const std::optional<Box3D>& except = std::nullopt) {
  const VoxelGridSpec& spec = f.volume.spec();
  int n = 0;
  for (int z = 0; z < spec.dims.z(); ++z) {
    for (int y = 0; y < spec.dims.y(); ++y) {
      for (int x = 0; x < spec.dims.x(); ++x) {
        if (!f.volume.isOccupied(spec.flatIndex(x, y, z))) continue;
        const Eigen::Vector3d c = f.global_from_volume * (spec.min + spec.voxel_size.cwiseProduct(Eigen::Vector3d(x + 0.5, y + 0.5, z + 0.5)));
        n += box.contains(c) && !(except && except->contains(c));
      }
    }
  }
  return n;
}

TEST(LogLoop, TheOccupancyAtASimulatedTimeMovesTheAgentsWithTheLog) {
  const auto ds = nuscenes::Dataset::load(tinySet(), "v1.0-synth");
  const LoggedScene scene(ds, ds.tables().scene.front());
  LogOccupancy occupancy(tinySet() / "occupancy" / "openocc_v1");
  const double t0 = 0.5, t1 = 0.95;  // one key frame's labels for both
  ASSERT_EQ(scene.keyFrameAt(t1).t, t0);
  const LoggedTrack* mover = nullptr;
  for (const auto& t : scene.tracks().tracks()) {
    const auto a = LoggedTracks::boxAt(t, t0), b = LoggedTracks::boxAt(t, t1);
    if (a && b && (b->center - a->center).norm() > 2.5 && t.category.rfind("vehicle.", 0) == 0) mover = &t;
  }
  ASSERT_NE(mover, nullptr) << "the tiny set has a vehicle moving 2.5 m in 0.45 s";
  const Box3D at0 = *LoggedTracks::boxAt(*mover, t0), at1 = *LoggedTracks::boxAt(*mover, t1);
  const auto f0 = occupancy.at(scene, t0, scene.tracks().shapesAt(t0));
  const auto f1 = occupancy.at(scene, t1, scene.tracks().shapesAt(t1));
  ASSERT_TRUE(f0 && f1);
  EXPECT_GT(occupiedInside(*f0, at0), 20);
  EXPECT_GT(occupiedInside(*f1, at1), 20) << "the vehicle is where the log has it at t1";
  // Where it was and no longer is, its voxels are gone (freed and re-placed, not left behind); a
  // voxel that overlaps the new box has its centre up to a voxel outside it.
  Box3D near1 = at1;
  near1.size.array() += 2 * f1->volume.spec().voxel_size.x();
  EXPECT_GT(occupiedInside(*f0, at0, near1), 5);
  EXPECT_EQ(occupiedInside(*f1, at0, near1), 0);
  // The volume stays where the key frame's LiDAR was.
  EXPECT_LT((f1->global_from_volume.translation() - scene.keyFrameAt(t0).global_from_lidar.translation()).norm(), 1e-9);
}

void writeExperiment(const std::filesystem::path& file, const std::string& rows,
                     const std::string& params = "{replan_rate_hz: 2}") {
  testing::writeText(file, "rows:\n" + rows + "params: " + params + "\nscoring: " +
                               (testing::projectRoot() / "configs/scoring/nuplan_closedloop.yaml").string() +
                               "\nbootstrap: 20\nlogs: {split: all}\n");
}

std::string row(const std::string& name, const std::string& source, const std::string& rasterizer, const std::string& planner) {
  return "  - {name: \"" + name + "\", source: " + source + ", rasterizer: " + rasterizer + ", planner: " +
         (testing::projectRoot() / "configs/planners" / planner).string() + "}\n";
}

TEST(LogLoop, TheExperimentDrivesRowsThroughEveryLoggedScene) {
  testing::TempDir dir;
  writeExperiment(dir / "exp.yaml", row("Log future", "gt_boxes", "boxes", "log_future.yaml") +
                                        row("Bbox GT", "gt_boxes", "boxes", "stp3_closedloop.yaml") +
                                        row("Occupancy GT", "gt_occupancy", "occupancy", "stp3_closedloop.yaml"));
  ClosedLoopSelection sel;
  sel.dataroot = tinySet();
  const auto summary = runClosedLoop(dir / "exp.yaml", dir / "out", sel);
  ASSERT_EQ(summary.size(), 3u);
  EXPECT_EQ(summary[0].episodes, 2);  // one per scene
  EXPECT_NEAR(summary[0].progress_ratio.mean, 1.0, 0.1);  // lqr_pid tracking the log: a little behind it
  EXPECT_EQ(summary[0].at_fault_episodes, 0);
  EXPECT_EQ(summary[1].episodes, 2);
  EXPECT_EQ(summary[2].episodes, 2) << summary[2].missing;  // the set's labels at the simulated pose
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "episodes" / "synth-0000" / "Log_future.jsonl"));
  // A rerun resumes: nothing left to drive, the same summary.
  const auto again = runClosedLoop(dir / "exp.yaml", dir / "out", sel);
  EXPECT_DOUBLE_EQ(again[1].score.mean, summary[1].score.mean);
  // SUMO's backends cannot replay a log.
  writeExperiment(dir / "sumo.yaml", row("Bbox GT", "gt_boxes", "boxes", "stp3_closedloop.yaml"),
                  "{replan_rate_hz: 2, traffic: sumo_reactive}");
  OCCLOOP_EXPECT_THROW_WITH(runClosedLoop(dir / "sumo.yaml", dir / "out2", sel), ConfigError, "sumo.yaml", "sumo_reactive",
                            "log_replay");
}

TEST(LogLoop, ALogOfOneKeyFrameIsRefused) {
  const auto root = testing::fixture("nuscenes-1frame");
  if (!root) GTEST_SKIP() << testing::fixtureMissingMessage("nuscenes-1frame");
  testing::TempDir dir;
  writeExperiment(dir / "exp.yaml", row("Bbox GT", "gt_boxes", "boxes", "stp3_closedloop.yaml"));
  ClosedLoopSelection sel;
  sel.dataroot = *root;
  sel.version = "v1.0-mini";
  OCCLOOP_EXPECT_THROW_WITH(runClosedLoop(dir / "exp.yaml", dir / "out", sel), nuscenes::DatasetError, "1 key frame",
                            "at least two", "logged future");
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

EpisodeMetrics cleanRollout(double progress_m) {
  EpisodeMetrics m;
  m.at_fault_by_kind = {{"vehicle", 0}, {"vru", 0}, {"static", 0}};
  m.progress_m = progress_m;
  m.subscores["time_to_collision"] = 1.0;
  return m;
}

TEST(Pdms, ACollisionOrLeavingTheDrivableAreaZeroesIt) {
  const PdmsConfig c;
  EXPECT_DOUBLE_EQ(pdmScore(cleanRollout(20.0), 20.0, c).score, 1.0);
  EpisodeMetrics hit = cleanRollout(20.0);
  hit.at_fault_by_kind["vehicle"] = 1;
  EXPECT_DOUBLE_EQ(pdmScore(hit, 20.0, c).score, 0.0);
  hit.at_fault_by_kind["vehicle"] = 0;
  hit.at_fault_by_kind["static"] = 1;  // a static object only: NC 0.5
  EXPECT_DOUBLE_EQ(pdmScore(hit, 20.0, c).score, 0.5);
  EpisodeMetrics off = cleanRollout(20.0);
  off.drivable_compliant = false;
  EXPECT_DOUBLE_EQ(pdmScore(off, 20.0, c).score, 0.0);
  // Progress against the reference, NAVSIM's threshold below which it is 1, comfort.
  EXPECT_DOUBLE_EQ(pdmScore(cleanRollout(10.0), 20.0, c).ep, 0.5);
  EXPECT_NEAR(pdmScore(cleanRollout(10.0), 20.0, c).score, (5 + 5 * 0.5 + 2) / 12.0, 1e-12);
  EXPECT_DOUBLE_EQ(pdmScore(cleanRollout(2.0), 4.0, c).ep, 1.0);
  EpisodeMetrics jerky = cleanRollout(20.0);
  jerky.comfortable = false;
  EXPECT_NEAR(pdmScore(jerky, 20.0, c).score, 10.0 / 12.0, 1e-12);
}

// A worked TTC case: the ego at 10 m/s behind a standing car; 0.95 s is the threshold.
TEST(Pdms, TheTimeToCollisionTermOfAWorkedCase) {
  const auto rollout = [](double gap_m) {
    EpisodeTrace trace;
    BicycleState ego;
    ego.speed = 10.0;
    StepState st{0.1, ego, 1.0, 0.0, INFINITY};
    trace.steps.push_back(st);
    ActorShape car;
    car.id = "car";
    car.category = "vehicle.car";
    const Box3D me = egoBox(ego);
    car.body.center = me.center + Eigen::Vector3d(0.5 * me.length() + gap_m + 2.3, 0, 0);
    car.body.size = {4.6, 1.9, 1.5};
    car.full_extent = car.body;
    car.parts = {{car.body, 1}};
    trace.ttc.push_back(timeToCollision(ego, {car}, 3.0));
    trace.on_drivable.push_back(true);
    trace.wrong_way_m.push_back(0.0);
    trace.nearest_actor_m.push_back(gap_m);
    return pdmScore(episodeMetrics(trace, 1.0, 100.0, ScoringConfig{}, egoVehicle().wheelbase), 1.0, PdmsConfig{});
  };
  EXPECT_DOUBLE_EQ(rollout(8.0).ttc, 0.0) << "8 m at 10 m/s: 0.8 s to contact";
  EXPECT_DOUBLE_EQ(rollout(12.0).ttc, 1.0) << "12 m: 1.2 s";
  EXPECT_NEAR(rollout(8.0).score, 7.0 / 12.0, 1e-12);  // EP 1 (under the threshold), comfort 1
}

TEST(Pdms, EveryKeyFrameWithAHorizonAheadIsScored) {
  testing::TempDir dir;
  testing::writeText(dir / "exp.yaml", "rows:\n" + row("Log future", "gt_boxes", "boxes", "log_future.yaml") +
                                           row("Constant velocity", "gt_boxes", "boxes", "constant_velocity.yaml") +
                                           "scoring: " + (testing::projectRoot() / "configs/scoring/nuplan_closedloop.yaml").string() +
                                           "\nbootstrap: 20\nlogs: {split: all, mode: pdms, pdms: {reference_planner: " +
                                           (testing::projectRoot() / "configs/planners/pdm_closed.yaml").string() + "}}\n");
  ClosedLoopSelection sel;
  sel.dataroot = tinySet();
  const auto summary = runClosedLoop(dir / "exp.yaml", dir / "out", sel);
  EXPECT_EQ(summary[0].episodes, 2);  // 7 key frames of 3 s scenes: only the first has 3 s ahead
  EXPECT_GT(summary[0].score.mean, 0.5) << "the logged future";
  EXPECT_LT(summary[1].score.mean, summary[0].score.mean);
  const std::string md = testing::readText(dir / "out" / "summary.md");
  EXPECT_NE(md.find("PDMS@3s"), std::string::npos);
  const std::string lines = testing::readText(dir / "out" / "results.jsonl");
  EXPECT_NE(lines.find("\"pdms\""), std::string::npos);
  EXPECT_NE(lines.find("reference_progress_m"), std::string::npos);
  // Ranked against the closed loop on the same logs: both rows scored in both.
  testing::writeText(dir / "cl.yaml", "rows:\n" + row("Log future", "gt_boxes", "boxes", "log_future.yaml") +
                                          row("Constant velocity", "gt_boxes", "boxes", "constant_velocity.yaml") + "scoring: " +
                                          (testing::projectRoot() / "configs/scoring/nuplan_closedloop.yaml").string() +
                                          "\nbootstrap: 20\nlogs: {split: all}\n");
  runClosedLoop(dir / "cl.yaml", dir / "cl", sel);
  sel.rank_against = (dir / "cl" / "summary.json").string();
  runClosedLoop(dir / "exp.yaml", dir / "ranked", sel);
  const auto comparison = nlohmann::json::parse(testing::readText(dir / "ranked" / "comparison.json"));
  ASSERT_TRUE(comparison.contains("versus_closed_loop"));
  EXPECT_EQ(comparison["versus_closed_loop"]["rows"].size(), 2u);
  EXPECT_DOUBLE_EQ(comparison["versus_closed_loop"]["spearman"].get<double>(), 1.0) << "the log future first in both";
  EXPECT_EQ(comparison["versus_closed_loop"]["scenarios"].get<int>(), 2);  // resampled over the two scenes
  const auto ci = comparison["versus_closed_loop"]["spearman_over_scenarios_ci"];
  EXPECT_LE(ci[0].get<double>(), ci[1].get<double>());
}

// PDMS plans once per key frame with the ego at its logged pose, so a row that reads what the log
// recorded there runs on the log's own sample: predictions keyed by its sample token (here a
// detection results file holding the log's boxes) drive as the GT boxes do; the closed loop on
// logs, whose ego is elsewhere, still refuses the row.
TEST(Pdms, ARowReadingPredictionsByTokenPlansOnTheKeyFramesSample) {
  testing::TempDir dir;
  const auto ds = nuscenes::Dataset::load(tinySet(), "v1.0-synth");
  EvalBoxes as_results;
  const DetectionGroundTruth gt = loadDetectionGroundTruth(ds, {});
  for (const auto& token : gt.boxes.sampleTokens()) {
    for (DetectionBox b : gt.boxes.at(token)) {
      b.score = 1.0;
      if (!b.velocity.allFinite()) b.velocity.setZero();
      as_results[token].push_back(b);
    }
  }
  writeDetectionResults(dir / "boxes.json", as_results, {{"use_camera", true}});
  const std::string planner = (testing::projectRoot() / "configs/planners/pdm_closed.yaml").string();
  const std::string rows = "rows:\n" + row("Bbox GT", "gt_boxes", "boxes", "pdm_closed.yaml") +
                           "  - {name: \"Bbox pred (file)\", source: pred_boxes, rasterizer: boxes, planner: " + planner +
                           ", source_options: {path: " + (dir / "boxes.json").string() + "}}\n" + "scoring: " +
                           (testing::projectRoot() / "configs/scoring/nuplan_closedloop.yaml").string() + "\nbootstrap: 20\n";
  testing::writeText(dir / "pdms.yaml", rows + "logs: {split: all, mode: pdms, pdms: {reference_planner: " + planner + "}}\n");
  testing::writeText(dir / "cl.yaml", rows + "logs: {split: all}\n");
  ClosedLoopSelection sel;
  sel.dataroot = tinySet();
  const auto pdms = runClosedLoop(dir / "pdms.yaml", dir / "pdms", sel);
  ASSERT_EQ(pdms.size(), 2u);
  EXPECT_TRUE(pdms[1].missing.empty()) << pdms[1].missing;
  EXPECT_EQ(pdms[1].episodes, pdms[0].episodes);
  EXPECT_EQ(pdms[1].episodes, 2);
  EXPECT_NEAR(pdms[1].score.mean, pdms[0].score.mean, 0.05) << "the log's boxes, read by token, plan as the GT boxes";
  const auto closed = runClosedLoop(dir / "cl.yaml", dir / "cl", sel);
  EXPECT_NE(closed[1].missing.find("sample tokens"), std::string::npos) << closed[1].missing;
}

// EPDMS in the results lines; its extended comfort reads the row's rollout from the key frame
// before, which a resumed run re-runs: the lines a resumed run writes equal the uninterrupted ones.
TEST(Pdms, EpdmsIsScoredAndAResumedRunScoresItAsAnUninterruptedOne) {
  testing::TempDir dir;
  // A 1 s horizon, so that the tiny set's 3 s scenes have windows 0.5 s after another.
  testing::writeText(dir / "log_future.yaml", "planner: log_future\nparams: {steps: 2, dt: 0.5}\n");
  testing::writeText(dir / "constant_velocity.yaml", "planner: constant_velocity\nparams: {steps: 2, dt: 0.5}\n");
  const auto own = [&](const std::string& name, const std::string& planner) {
    return "  - {name: \"" + name + "\", source: gt_boxes, rasterizer: boxes, planner: " + (dir / planner).string() + "}\n";
  };
  testing::writeText(dir / "exp.yaml", "rows:\n" + own("Log future", "log_future.yaml") +
                                           own("Constant velocity", "constant_velocity.yaml") + "scoring: " +
                                           (testing::projectRoot() / "configs/scoring/nuplan_closedloop.yaml").string() +
                                           "\nbootstrap: 20\nhorizon: {steps: 2, dt: 0.5}\nlogs: {split: all, mode: pdms, pdms: "
                                           "{reference_planner: " + (testing::projectRoot() / "configs/planners/pdm_closed.yaml").string() +
                                           ", human_planner: " + (dir / "log_future.yaml").string() + "}}\n");
  ClosedLoopSelection sel;
  sel.dataroot = tinySet();
  const auto summary = runClosedLoop(dir / "exp.yaml", dir / "out", sel);
  ASSERT_TRUE(summary[0].epdms.has_value());
  EXPECT_GT(summary[0].epdms->mean, 0.5) << "the logged future";
  const auto lines = [&] {
    std::map<std::string, nlohmann::json> by_key;
    std::istringstream text(testing::readText(dir / "out" / "results.jsonl"));
    for (std::string l; std::getline(text, l);) {
      const auto j = nlohmann::json::parse(l);
      by_key[j["row"].get<std::string>() + "|" + j["episode"].get<std::string>()] = j["epdms"];
    }
    return by_key;
  };
  const auto full = lines();
  int with_ec = 0;
  for (const auto& [key, e] : full) with_ec += e["ec"].is_number();
  EXPECT_GT(with_ec, 4) << "windows 0.5 s after another have a rollout before";
  // Keep only each scene's first window's lines, and run again.
  std::string kept;
  std::istringstream text(testing::readText(dir / "out" / "results.jsonl"));
  for (std::string l; std::getline(text, l);) {
    if (nlohmann::json::parse(l)["episode"].get<std::string>().find("#0") != std::string::npos) kept += l + "\n";
  }
  testing::writeText(dir / "out" / "results.jsonl", kept);
  runClosedLoop(dir / "exp.yaml", dir / "out", sel);
  const auto resumed = lines();
  ASSERT_EQ(resumed.size(), full.size());
  for (const auto& [key, e] : full) EXPECT_EQ(resumed.at(key).dump(), e.dump()) << key;
}

TEST(Pdms, TheKeyFrameObservationServesOnlyThePlanAtTheKeyFrame) {
  const auto ds = nuscenes::Dataset::load(tinySet(), "v1.0-synth");
  const LoggedScene scene(ds, ds.tables().scene.front());
  const auto windows = scene.keyFrameWindows(3.0);
  ASSERT_FALSE(windows.empty());
  SampleBuilderParams params;
  params.future = 1;
  const SampleBuilder samples(ds, params);
  KeyFrameObservations observations(samples, scene, windows[0], Horizon{});
  EgoObservation ego;
  ego.world_from_ego = scene.egoPoseAt(windows[0].start_s);
  std::map<std::string, double> stage_ms;
  const Observation o = observations.observe(ego, {}, stage_ms);
  EXPECT_EQ(o.sample_token, windows[0].sample_token);
  EXPECT_FALSE(o.gt_boxes.empty()) << "the key frame's annotated boxes";
  ego.timestamp_us = 100000;
  EXPECT_THROW(observations.observe(ego, {}, stage_ms), std::logic_error);
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

// Open vs closed on the same scenes: the open loop on the tiny set's logs and the closed loop on
// them rank the same rows, with an interval from resampling the scenes.
TEST(LogLoop, OpenAndClosedOnTheSameScenesRankWithAnInterval) {
  testing::TempDir dir;
  OpenLoopConfig open;
  open.split = "all";
  open.samples.past = 0;  // tiny scenes: one sample each
  open.bootstrap = 20;
  const auto openRow = [](const std::string& name, const std::string& planner) {
    RowConfig r;
    r.name = name;
    r.pipeline.planner = (testing::projectRoot() / "configs/planners" / planner).string();
    return r;
  };
  open.rows = {openRow("Log future", "log_future.yaml"), openRow("Constant velocity", "constant_velocity.yaml"),
               openRow("Stop", "stop.yaml")};
  runOpenLoop(open, tinySet(), dir / "open");
  testing::writeText(dir / "cl.yaml", "rows:\n" + row("Log future", "gt_boxes", "boxes", "log_future.yaml") +
                                          row("Constant velocity", "gt_boxes", "boxes", "constant_velocity.yaml") +
                                          row("Stop", "gt_boxes", "boxes", "stop.yaml") + "scoring: " +
                                          (testing::projectRoot() / "configs/scoring/nuplan_closedloop.yaml").string() +
                                          "\nbootstrap: 20\nlogs: {split: all}\n");
  ClosedLoopSelection sel;
  sel.dataroot = tinySet();
  sel.open_loop_summary = (dir / "open" / "summary.json").string();
  runClosedLoop(dir / "cl.yaml", dir / "cl", sel);
  const auto comparison = nlohmann::json::parse(testing::readText(dir / "cl" / "comparison.json"));
  ASSERT_FALSE(comparison["open_vs_closed"].empty());
  const auto& l2 = comparison["open_vs_closed"][0];
  EXPECT_EQ(l2["open_metric"], "l2_m");
  EXPECT_EQ(l2["rows"].size(), 3u);
  EXPECT_EQ(l2["scenes"].get<int>(), 2);
  EXPECT_LE(l2["spearman_over_scenes_ci"][0].get<double>(), l2["spearman_over_scenes_ci"][1].get<double>());
  EXPECT_NE(testing::readText(dir / "cl" / "summary.md").find("Spearman over the scenes"), std::string::npos);
}

}  // namespace
}  // namespace occloop
