// The open-loop comparison on the tiny synthetic set: rows, metrics, incremental results, resume.

#include "sim/openloop/openloop_experiment.hpp"

#include <gtest/gtest.h>

#include "core/classes/class_tables.hpp"
#include "core/config/yaml_config.hpp"
#include "core/geometry/polyline.hpp"
#include <nlohmann/json.hpp>
#include "core/formats/npy.hpp"
#include "perception/occnet/occnet_source.hpp"
#include "sim/openloop/sample_builder.hpp"
#include "sim/synth/synth_logs.hpp"
#include "tests/perception/occnet_test_model.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

TEST(OpenLoop, RunsRowsWritesResultsAndResumes) {
  testing::TempDir dir;
  const auto synth = loadYamlFile<SynthConfig>(testing::projectRoot() / "configs/synth/tiny.yaml");
  generateSynthLogs(synth, dir / "data", testing::projectRoot());
  OpenLoopConfig cfg;
  cfg.split = "all";
  cfg.samples.past = 0;  // tiny scenes hold 7 key frames: one sample each with 6 future ones
  cfg.bootstrap = 50;
  cfg.export_dir = (dir / "export").string();
  const std::string planner = (testing::projectRoot() / "configs/planners/stp3.yaml").string();
  const auto row = [&](std::string name, std::string source, std::string rasterizer) {
    RowConfig r;
    r.name = std::move(name);
    r.pipeline.source = std::move(source);
    r.pipeline.rasterizer = std::move(rasterizer);
    r.pipeline.planner = planner;
    return r;
  };
  RowConfig noisy = row("Bbox GT", "gt_boxes", "boxes");
  noisy.pipeline.noise.drop = 1.0;  // every box dropped: the planner sees an empty road
  cfg.rows = {row("Bbox GT", "gt_boxes", "boxes"), row("Occupancy GT", "gt_occupancy", "occupancy"),
              row("Model", "no_such_model", "occupancy"), noisy};
  // The occupancy index of the whole set: train and val entries.
  cfg.samples.occupancy_index = "occupancy/openocc_v1/occ_gt_train.json";
  const auto rows = runOpenLoop(cfg, dir / "data", dir / "out");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[3].name, "Bbox GT - noisy GT (drop 100%)");
  EXPECT_EQ(rows[3].samples, 2);
  EXPECT_EQ(rows[0].samples, 2);
  EXPECT_TRUE(std::isfinite(rows[0].l2.at[2].mean));
  EXPECT_GE(rows[0].l2.at[2].mean, rows[0].l2.at[0].mean);  // errors grow with the horizon
  // Occupancy GT has the train scene's occupancy only (val is in the other index file).
  EXPECT_EQ(rows[1].samples, 1);
  EXPECT_TRUE(rows[1].has_occ_metric);
  EXPECT_EQ(rows[2].samples, 0);
  EXPECT_NE(rows[2].missing.find("no_such_model"), std::string::npos);
  const std::string jsonl = testing::readText(dir / "out" / "results.jsonl");
  EXPECT_EQ(std::count(jsonl.begin(), jsonl.end(), '\n'), 5);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "summary.md"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "config.resolved.yaml"));
  EXPECT_NE(testing::readText(dir / "out" / "run_info.yaml").find("sumo_version"), std::string::npos);
  // Read from YAML, the unregistered source is an error naming the file, the key and the known names.
  OCCLOOP_EXPECT_THROW_WITH(loadYamlFile<OpenLoopConfig>(dir / "out" / "config.resolved.yaml"), ConfigError,
                            "config.resolved.yaml:", "rows[2].source", "unknown perception source 'no_such_model'",
                            "gt_occupancy");
  // The export holds what the metrics consumed.
  int exported = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir / "export")) exported += e.path().extension() == ".npz";
  EXPECT_EQ(exported, 5);
  const NpzArchive npz = readNpz(*std::filesystem::directory_iterator(dir / "export" / "Bbox_GT"));
  EXPECT_EQ(npz.at("plan").shape, (std::vector<std::size_t>{6, 3}));
  EXPECT_EQ(npz.at("obstacles").shape, (std::vector<std::size_t>{6, 200, 200}));
  EXPECT_EQ(npz.at("command").size(), 1u);
  // Every row against the first; with `paired`, a table per reference (and their labels checked).
  EXPECT_EQ(nlohmann::json::parse(testing::readText(dir / "out" / "paired_differences.json"))["reference"], "Bbox GT");
  OpenLoopConfig paired = cfg;
  paired.paired = {{"Bbox GT", "Bbox GT - noisy GT (drop 100%)"}, {"Occupancy GT", "Bbox GT"}};
  runOpenLoop(paired, dir / "data", dir / "out");
  const auto pairs = nlohmann::json::parse(testing::readText(dir / "out" / "paired_differences.json"))["pairs"];
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0]["reference"], "Bbox GT - noisy GT (drop 100%)");
  EXPECT_EQ(pairs[0]["rows"][0]["row"], "Bbox GT");
  EXPECT_EQ(pairs[1]["rows"][0]["samples"], 1);  // Occupancy GT shares one sample with Bbox GT
  EXPECT_NE(testing::readText(dir / "out" / "summary.md").find("row - Bbox GT - noisy GT (drop 100%)"), std::string::npos);
  paired.paired = {{"Occupancy GT", "Bbox"}};
  OCCLOOP_EXPECT_THROW_WITH(runOpenLoop(paired, dir / "data", dir / "out"), ConfigError, "paired", "'Bbox'");
  // A rerun keeps the lines and computes nothing again.
  const auto again = runOpenLoop(cfg, dir / "data", dir / "out");
  EXPECT_EQ(testing::readText(dir / "out" / "results.jsonl"), jsonl);
  EXPECT_EQ(again[0].samples, 2);
  EXPECT_DOUBLE_EQ(again[0].l2.at[2].mean, rows[0].l2.at[2].mean);
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "results.jsonl.stale"));
  // An edited row keeps its label but not its results: they move to results.jsonl.stale.
  cfg.rows[0].pipeline.classes = "all";
  const auto edited = runOpenLoop(cfg, dir / "data", dir / "out");
  EXPECT_EQ(edited[0].samples, 2);
  const std::string stale = testing::readText(dir / "out" / "results.jsonl.stale");
  EXPECT_EQ(std::count(stale.begin(), stale.end(), '\n'), 2);
  const std::string now = testing::readText(dir / "out" / "results.jsonl");
  EXPECT_EQ(std::count(now.begin(), now.end(), '\n'), 5);
  // A run over fewer samples reports only those, though the file holds more.
  cfg.max_samples = 1;
  EXPECT_EQ(runOpenLoop(cfg, dir / "data", dir / "out")[0].samples, 1);
  // The same rows on another copy of the data are not taken from this file.
  std::filesystem::copy(dir / "data", dir / "copy", std::filesystem::copy_options::recursive);
  cfg.max_samples = 0;
  runOpenLoop(cfg, dir / "copy", dir / "out");
  const std::string stale2 = testing::readText(dir / "out" / "results.jsonl.stale");
  EXPECT_EQ(std::count(stale2.begin(), stale2.end(), '\n'), 2 + 5);

  // The ego state comes from the CAN bus where the set has it, close to the pose-derived one.
  const auto ds = nuscenes::Dataset::load(dir / "data", "v1.0-synth");
  SampleBuilderParams sp = cfg.samples;
  const SampleBuilder can(ds, sp);
  sp.can_bus = false;
  const SampleBuilder poses(ds, sp);
  ASSERT_FALSE(can.tokens().empty());
  const OpenLoopSample a = can.build(can.tokens()[0]), b = poses.build(can.tokens()[0]);
  EXPECT_TRUE(a.ego_from_can_bus);
  EXPECT_FALSE(b.ego_from_can_bus);
  EXPECT_NEAR(a.observation.ego.speed, b.observation.ego.speed, 1.5);
  EXPECT_TRUE(a.observation.map.has_value());  // the map expansion, rasterized

  // A GT end point as the target is named in the label; the metric's classes can be vehicles only.
  RowConfig target = row("Bbox GT", "gt_boxes", "boxes");
  target.pipeline.target = "gt_endpoint";
  EXPECT_EQ(rowLabel(target), "Bbox GT - target: GT end point");
  cfg.rows = {row("Bbox GT", "gt_boxes", "boxes"), target};
  cfg.metric_classes = "vehicle";
  const auto vehicles = runOpenLoop(cfg, dir / "data", dir / "out_vehicles");
  ASSERT_EQ(vehicles.size(), 2u);
  EXPECT_EQ(vehicles[1].samples, 2);
  EXPECT_LE(vehicles[1].l2.at[2].mean, vehicles[0].l2.at[2].mean + 1e-9);  // knowing where to end helps
  // The resolved config loads again and describes the same rows.
  const auto resolved = loadYamlFile<OpenLoopConfig>(dir / "out_vehicles" / "config.resolved.yaml");
  ASSERT_EQ(resolved.rows.size(), 2u);
  EXPECT_EQ(rowLabel(resolved.rows[1]), vehicles[1].name);
  EXPECT_EQ(resolved.metric_classes, "vehicle");

  // Predictions from files: the GT written as a detection results JSON and the GT occupancy index
  // read as predictions give the GT rows' numbers; a missing file makes its row missing.
  nlohmann::json results = nlohmann::json::object();
  for (const auto& sample : ds.tables().sample) {
    nlohmann::json list = nlohmann::json::array();
    for (const Box3D& box : ds.boxes(sample, nuscenes::BoxFrame::Global)) {
      const auto cls = detectionClassOfCategory(box.category);
      if (!cls) continue;
      const Eigen::Quaterniond q = box.rotation;
      list.push_back({{"sample_token", sample.token.str()}, {"translation", {box.center.x(), box.center.y(), box.center.z()}},
                      {"size", {box.width(), box.length(), box.height()}}, {"rotation", {q.w(), q.x(), q.y(), q.z()}},
                      {"velocity", {box.hasVelocity() ? box.velocity.x() : 0.0, box.hasVelocity() ? box.velocity.y() : 0.0}},
                      {"detection_name", std::string(toString(*cls))}, {"detection_score", 0.9}});
    }
    results[sample.token.str()] = list;
  }
  testing::writeText(dir / "detections.json", nlohmann::json({{"meta", {{"use_lidar", true}}}, {"results", results}}).dump());
  RowConfig pred_boxes = row("Bbox pred (file)", "pred_boxes", "boxes");
  pred_boxes.pipeline.source_options.path = (dir / "detections.json").string();
  RowConfig pred_occ = row("Occupancy pred (file)", "pred_occupancy", "occupancy");
  pred_occ.pipeline.source_options.path = (dir / "data" / "occupancy/openocc_v1/occ_gt_train.json").string();
  RowConfig absent = row("Occupancy pred (absent)", "pred_occupancy", "occupancy");
  absent.pipeline.source_options.path = (dir / "nothing.json").string();
  cfg.metric_classes = "vehicle_pedestrian";
  cfg.rows = {row("Bbox GT", "gt_boxes", "boxes"), pred_boxes, row("Occupancy GT", "gt_occupancy", "occupancy"), pred_occ, absent};
  const auto preds = runOpenLoop(cfg, dir / "data", dir / "out_preds");
  ASSERT_EQ(preds.size(), 5u);
  EXPECT_EQ(preds[1].samples, preds[0].samples);
  EXPECT_NEAR(preds[1].l2.at[2].mean, preds[0].l2.at[2].mean, 1e-6);
  EXPECT_EQ(preds[3].samples, 1);
  EXPECT_NEAR(preds[3].l2.at[2].mean, preds[2].l2.at[2].mean, 1e-9);
  EXPECT_EQ(preds[4].samples, 0);
  EXPECT_NE(preds[4].missing.find("nothing.json"), std::string::npos) << preds[4].missing;
}

// samples.route: logged gives each observation the route its scene's ego drove, as the closed loop
// gives its own (5 m behind to 60 m ahead at 2 m, ego frame): the expert's future lies on it, and
// a route-following planner (PDM-like) plans there; without it that row is missing, saying why.
TEST(OpenLoop, TheLoggedRouteLetsRouteFollowingPlannersPlanOnLogs) {
  testing::TempDir dir;
  const auto synth = loadYamlFile<SynthConfig>(testing::projectRoot() / "configs/synth/tiny.yaml");
  generateSynthLogs(synth, dir / "data", testing::projectRoot());
  const auto ds = nuscenes::Dataset::load(dir / "data", "v1.0-synth");
  SampleBuilderParams sp;
  sp.past = 0;
  EXPECT_TRUE(SampleBuilder(ds, sp).build(SampleBuilder(ds, sp).tokens()[0]).observation.route.centreline.empty());
  sp.route = "logged";
  const SampleBuilder builder(ds, sp);
  const OpenLoopSample sample = builder.build(builder.tokens()[0]);
  const auto& line = sample.observation.route.centreline;
  ASSERT_EQ(line.size(), 33u);  // -5, -3, ..., 59 m
  EXPECT_NEAR(line[2].norm(), 0.0, 1.0);  // 2 m steps from 5 m behind: the third point is the ego's
  EXPECT_LT(line.front().x(), 0.0);
  for (const auto& p : sample.gt_future.points) {
    EXPECT_LT(std::abs(projectOntoPolyline(line, {p.x, p.y}).lateral), 0.2) << p.t;  // the logged future lies on it
  }

  OpenLoopConfig cfg;
  cfg.split = "all";
  cfg.samples.past = 0;
  cfg.bootstrap = 20;
  RowConfig pdm;
  pdm.name = "PDM-like";
  pdm.pipeline.source = "gt_occupancy";
  pdm.pipeline.rasterizer = "occupancy";
  pdm.pipeline.planner = (testing::projectRoot() / "configs/planners/pdm_closed.yaml").string();
  cfg.samples.occupancy_index = "occupancy/openocc_v1/occ_gt_train.json";
  cfg.rows = {pdm};
  const auto without = runOpenLoop(cfg, dir / "data", dir / "without");
  EXPECT_EQ(without[0].samples, 0);
  EXPECT_NE(without[0].missing.find("route"), std::string::npos) << without[0].missing;
  cfg.samples.route = "logged";
  const auto with = runOpenLoop(cfg, dir / "data", dir / "with");
  EXPECT_EQ(with[0].samples, 1) << with[0].missing;
  EXPECT_LT(with[0].l2.at[2].mean, 5.0);  // along the logged route, near the expert
}

// The OccNet source in log replay: the samples carry the key frames' images with their
// projections, and the model's occupancy and segmentation rows plan on them; a camera the set
// lacks makes its row missing, naming the camera.
TEST(OpenLoop, OccNetRowsPlanOnTheLogsCameras) {
  testing::TempDir dir;
  const auto synth = loadYamlFile<SynthConfig>(testing::projectRoot() / "configs/synth/tiny.yaml");
  generateSynthLogs(synth, dir / "data", testing::projectRoot());
  const std::vector<std::string> rig = {"CAM_FRONT", "CAM_FRONT_RIGHT", "CAM_FRONT_LEFT",
                                        "CAM_BACK",  "CAM_BACK_LEFT",   "CAM_BACK_RIGHT"};
  const auto ds = nuscenes::Dataset::load(dir / "data", "v1.0-synth");
  SampleBuilderParams sp;
  sp.past = 0;
  SampleBuilder builder(ds, sp);
  builder.loadCameras(rig);
  ASSERT_FALSE(builder.tokens().empty());
  const Observation o = builder.build(builder.tokens()[0]).observation;
  ASSERT_EQ(o.cameras.size(), 6u);
  EXPECT_EQ(o.cameras[0].channel, "CAM_FRONT");
  EXPECT_EQ(o.cameras[0].image.width, 200);  // tiny.yaml renders at 1/8 of 1600 x 900
  EXPECT_EQ(o.cameras[0].image.height, 113);
  // A point 10 m ahead of the front camera at its height lands near the image's centre column,
  // 10 m deep; behind the back camera it is.
  const auto project = [&](std::size_t cam, const Eigen::Vector3d& p) -> Eigen::Vector3d {
    const Eigen::Vector4d h = o.cameras[cam].img_from_ego * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
    return {h.x() / h.z(), h.y() / h.z(), h.z()};
  };
  const Eigen::Vector3d ahead = project(0, {11.7, 0.0, 1.5});
  EXPECT_NEAR(ahead.x(), 100.0, 6.0);
  EXPECT_NEAR(ahead.y(), 56.0, 6.0);
  EXPECT_NEAR(ahead.z(), 10.0, 0.3);
  EXPECT_LT(project(3, {11.7, 0.0, 1.5}).z(), 0.0);

  registerOccNetSource();
  OpenLoopConfig cfg;
  cfg.split = "all";
  cfg.samples.past = 0;
  cfg.bootstrap = 20;
  const std::string planner = (testing::projectRoot() / "configs/planners/stp3.yaml").string();
  const auto row = [&](std::string name, std::string rasterizer, const std::filesystem::path& model) {
    RowConfig r;
    r.name = std::move(name);
    r.pipeline.source = "occnet";
    r.pipeline.source_options.path = model.string();
    r.pipeline.rasterizer = std::move(rasterizer);
    r.pipeline.planner = planner;
    return r;
  };
  const auto model = testing_occnet::saveTinySourceModel(dir / "model" / "model.pt", rig);
  std::vector<std::string> other = rig;
  other.back() = "CAM_SIDE";
  const auto side = testing_occnet::saveTinySourceModel(dir / "side" / "model.pt", other);
  cfg.rows = {row("Occupancy pred (OccNet)", "occupancy", model), row("Segmentation pred (OccNet)", "segmentation", model),
              row("Side camera", "occupancy", side)};
  const auto rows = runOpenLoop(cfg, dir / "data", dir / "out");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].samples, 2);
  EXPECT_TRUE(std::isfinite(rows[0].l2.at[2].mean));
  EXPECT_EQ(rows[1].samples, 2);
  EXPECT_EQ(rows[2].samples, 0);
  EXPECT_NE(rows[2].missing.find("no CAM_SIDE image"), std::string::npos) << rows[2].missing;
}

}  // namespace
}  // namespace occloop
