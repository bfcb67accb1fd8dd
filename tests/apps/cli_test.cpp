// The occloop command run as a user runs it: exit codes, output, files.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>

#include "core/formats/image_io.hpp"
#include "core/formats/occupancy_io.hpp"
#include "core/math/hash.hpp"
#include "tests/apps/cli_run.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

using testing::CliRun;
using testing::occloop;

// The help lists the binary's own commands and the torch module's (train-gru, train-occ, calibrate-occ, infer;
// apps/torch_module.hpp), and each kind's own help runs.
TEST(Cli, HelpListsTheSubcommands) {
  const CliRun r = occloop("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* cmd : {"info", "render", "convert-occ", "render-occ", "plan-viz", "openloop", "closedloop",
                          "train-gru", "train-occ", "calibrate-occ", "infer"}) {
    EXPECT_NE(r.out.find(cmd), std::string::npos) << r.out;
  }
  EXPECT_EQ(occloop("convert-occ --help").code, 0);
  const CliRun infer = occloop("--log-level warn infer --help");
  EXPECT_EQ(infer.code, 0) << infer.out;
  EXPECT_NE(infer.out.find("--checkpoint"), std::string::npos) << infer.out;
  const CliRun bad = occloop("no-such-command");
  EXPECT_NE(bad.code, 0);
}

// Runs each of `commands` with a copy of one of the build's libraries (`library`, relative to the
// build folder) alone in `dir`, found there before the binary's run path: a module that library
// loads from its own folder is missing.
std::vector<CliRun> withoutItsModule(const testing::TempDir& dir, const std::filesystem::path& library,
                                     const std::vector<std::string>& commands) {
  const std::filesystem::path built = std::filesystem::path(OCCLOOP_BINARY).parent_path().parent_path() / library;
  EXPECT_TRUE(std::filesystem::exists(built)) << built;
  std::filesystem::copy_file(built, dir / library.filename());
  ::setenv("LD_LIBRARY_PATH", dir.path().c_str(), 1);
  std::vector<CliRun> runs;
  for (const std::string& c : commands) runs.push_back(occloop(c));
  ::unsetenv("LD_LIBRARY_PATH");
  return runs;
}

// Without the torch module beside the registries' library, a torch command is an error naming the
// module's path, and the commands without torch run as before.
TEST(Cli, AMissingTorchModuleIsAClearErrorAndOnlyTorchCommandsNeedIt) {
  testing::TempDir dir;
  const auto runs = withoutItsModule(dir, "apps/liboccloop_registries.so", {"infer --help", "info --help"});
  EXPECT_EQ(runs[0].code, 1) << runs[0].out;
  EXPECT_NE(runs[0].out.find("cannot load " + (dir / "liboccloop_torch.so").string()), std::string::npos)
      << runs[0].out;
  EXPECT_EQ(runs[1].code, 0) << runs[1].out;
}

// The same for the SUMO module: a run that opens a SUMO simulation is an error naming the module's
// path beside liboccloop_sim.so; a command that runs none (here a scenario's check) runs as before.
TEST(Cli, AMissingSumoModuleIsAClearErrorAndOnlySumoRunsNeedIt) {
  testing::TempDir dir;
  const auto runs = withoutItsModule(dir, "sim/liboccloop_sim.so",
                                     {"closedloop --scenario scenarios/cut_in.yaml --out " + (dir / "out").string(),
                                      "check-scenario scenarios/cut_in.yaml --out " + (dir / "check").string()});
  EXPECT_NE(runs[0].code, 0) << runs[0].out;
  EXPECT_NE(runs[0].out.find("cannot load " + (dir / "liboccloop_sumo.so").string()), std::string::npos)
      << runs[0].out;
  EXPECT_EQ(runs[1].code, 0) << runs[1].out;
}

TEST(Cli, InfoOnTheFixture) {
  const auto root = testing::fixture("nuscenes-1frame");
  if (!root) GTEST_SKIP() << testing::fixtureMissingMessage("nuscenes-1frame");
  const CliRun r = occloop("info " + root->string() + " --check-files");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("scenes    1   samples 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sample_data 7"), std::string::npos);
  EXPECT_NE(r.out.find("annotations 68"), std::string::npos);
  EXPECT_NE(r.out.find("pedestrian                   30"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("problems: none"), std::string::npos);
  const CliRun json = occloop("info " + root->string() + " --json");
  EXPECT_NE(json.out.find("\"annotations\": 68"), std::string::npos) << json.out;
  EXPECT_EQ(occloop("info " + root->string() + " --strict").code, 0);
}

// With problems, info lists them all and counts what it can; --strict makes them an exit code.
TEST(Cli, InfoListsEveryProblemAndStrictFails) {
  const auto root = testing::fixture("nuscenes-1frame");
  if (!root) GTEST_SKIP() << testing::fixtureMissingMessage("nuscenes-1frame");
  testing::TempDir dir;
  testing::copyTree(*root, dir.path());
  const auto table = dir / "v1.0-mini" / "calibrated_sensor.json";
  std::string text = testing::readText(table);
  text.replace(text.find("247d2c4a18e3b80bbf2a36e8074afa45"), 32, std::string(32, '0'));
  testing::writeText(table, text);
  const CliRun r = occloop("info " + dir.path().string());
  EXPECT_EQ(r.code, 0) << r.out;
  // The LiDAR's calibration names no sensor, so the sample has no LIDAR_TOP key frame either.
  EXPECT_NE(r.out.find("problems: 2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no LIDAR_TOP key frame"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(unknown sensor)"), std::string::npos) << r.out;
  const CliRun strict = occloop("info " + dir.path().string() + " --strict");
  EXPECT_EQ(strict.code, 2) << strict.out;
}

TEST(Cli, ErrorsGoToStderrWithNonZeroExit) {
  testing::TempDir dir;
  const CliRun r = occloop("info " + dir.path().string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("error: "), std::string::npos);
  EXPECT_NE(r.out.find("no such version folder"), std::string::npos) << r.out;
  const CliRun missing = occloop("info /nonexistent/dataroot");
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.out.find("/nonexistent/dataroot"), std::string::npos) << missing.out;
}

// Settings outside their domain stop the command before it writes anything, naming the file, line,
// key and the allowed values (or the option); a version that would leave --out is refused.
TEST(Cli, SettingsOutsideTheirDomainAreRefusedBeforeAnythingRuns) {
  testing::TempDir dir;
  const std::string tiny = testing::readText(testing::projectRoot() / "configs/synth/tiny.yaml");
  // The tiny config with one top-level `key: value` line replaced (or added).
  const auto synth = [&](const std::string& name, const std::string& line) {
    const std::string key = line.substr(0, line.find(':') + 1);
    std::string text = "\n" + tiny;
    const std::size_t at = text.find("\n" + key);
    if (at == std::string::npos) text += line;
    else text.replace(at + 1, text.find('\n', at + 1) - at, line);
    testing::writeText(dir / name, text.substr(1));
    return occloop("synth --config " + (dir / name).string() + " --out " + (dir / ("out_" + name)).string());
  };
  for (const auto& [name, extra, expect] : std::vector<std::array<std::string, 3>>{
           {"a.yaml", "keyframe_interval: 0\n", "key 'keyframe_interval': 0, allowed 0.05 .. 60"},
           {"b.yaml", "visibility_pixel_stride: 0\n", "key 'visibility_pixel_stride': 0, allowed 1 .. 1000"},
           {"c.yaml", "val_fraction: 7\n", "key 'val_fraction': 7, allowed 0 .. 1"},
           {"d.yaml", "scene_seconds: 0\n", "key 'scene_seconds': 0, allowed (0, 3600]"},
           {"e.yaml", "version: ../x\n", "version '../x' must be a folder name"}}) {
    const CliRun r = synth(name, extra);
    EXPECT_NE(r.code, 0) << name;
    EXPECT_NE(r.out.find(expect), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(dir / "x")) << "nothing outside --out";
  }
  const CliRun speed = occloop("plan-viz --dataroot " + dir.path().string() + " --speed -5");
  EXPECT_NE(speed.code, 0);
  EXPECT_NE(speed.out.find("--speed"), std::string::npos) << speed.out;
}

TEST(Cli, RenderWritesTheBevAndSixCameras) {
  const auto root = testing::fixture("nuscenes-1frame");
  if (!root) GTEST_SKIP() << testing::fixtureMissingMessage("nuscenes-1frame");
  testing::TempDir dir;
  const CliRun r = occloop("render " + root->string() + " --sample ca9a282c9e77460f8360f564131a8af5 --out " +
                        dir.path().string());
  ASSERT_EQ(r.code, 0) << r.out;
  const ImageRGB bev = readPng(dir / "ca9a282c9e77460f8360f564131a8af5_lidar_bev.png");
  EXPECT_EQ(bev.width, 800);
  const ImageRGB front = readPng(dir / "ca9a282c9e77460f8360f564131a8af5_CAM_FRONT.png");
  EXPECT_EQ(front.width, 1600);
  EXPECT_EQ(front.height, 900);
  EXPECT_NE(r.out.find("CAM_FRONT.png  (46 box centres in view)"), std::string::npos) << r.out;
  int pngs = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, 7);
  const CliRun bad = occloop("render " + root->string() + " --sample 00000000000000000000000000000000 --out " +
                          dir.path().string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.out.find("sample: no row with token"), std::string::npos) << bad.out;
}

TEST(Cli, PlanVizDrawsAPlanOnOccupancyAndOnBoxes) {
  const auto occ = testing::fixture("occ3d-1frame");
  const auto nus = testing::fixture("nuscenes-1frame");
  if (!occ || !nus) GTEST_SKIP() << testing::fixtureMissingMessage("occ3d-1frame / nuscenes-1frame");
  testing::TempDir dir;
  const CliRun a = occloop("plan-viz --occupancy " + (*occ / "labels.npz").string() + " --classes full --speed 6 --out " +
                           (dir / "occ.png").string() + " --planner " +
                           (testing::projectRoot() / "configs/planners/stp3_ceres.yaml").string());
  ASSERT_EQ(a.code, 0) << a.out;
  EXPECT_NE(a.out.find("end of plan"), std::string::npos);
  EXPECT_EQ(readPng(dir / "occ.png").width, 800);
  const CliRun b = occloop("plan-viz --dataroot " + nus->string() + " --command left --out " + (dir / "box.png").string());
  ASSERT_EQ(b.code, 0) << b.out;
  const CliRun bad = occloop("plan-viz --out " + (dir / "x.png").string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.out.find("needs --occupancy FILE or --dataroot DIR"), std::string::npos) << bad.out;
}

// FNV-1a over every file's relative path and bytes, in path order.
std::string treeHash(const std::filesystem::path& root) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    const auto rel = std::filesystem::relative(e.path(), root);
    // (the parts and the folder's lock file are not the set's data)
    if (e.is_regular_file() && rel.string().rfind(".parts", 0) != 0 && rel.filename() != ".occloop.lock") files.push_back(rel);
  }
  std::sort(files.begin(), files.end());
  std::uint64_t h = kFnv1aBasis;
  auto mix = [&](const std::string& bytes) { h = fnv1a64(bytes, h); };
  for (const auto& f : files) {
    mix(f.string());
    mix(testing::readText(root / f));
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// The tiny synthetic set is byte-identical in two processes with different thread counts, and
// matches the golden hash committed here (regenerate it deliberately when generation changes).
TEST(Cli, SynthIsDeterministicAcrossProcessesAndThreads) {
  const std::string kGolden = "8d30085198d97c71";  // Debian 12: SUMO 1.15, GCC 12
  testing::TempDir dir;
  const std::string config = (testing::projectRoot() / "configs/synth/tiny.yaml").string();
  const CliRun a = occloop("synth --config " + config + " --out " + (dir / "a").string() + " --threads 1");
  ASSERT_EQ(a.code, 0) << a.out;
  const CliRun b = occloop("synth --config " + config + " --out " + (dir / "b").string() + " --threads 2");
  ASSERT_EQ(b.code, 0) << b.out;
  const std::string ha = treeHash(dir / "a"), hb = treeHash(dir / "b");
  EXPECT_EQ(ha, hb);
  EXPECT_EQ(ha, kGolden) << "the tiny set changed; if intended, set kGolden to " << ha;
  const CliRun info = occloop("info " + (dir / "a").string() + " --version v1.0-synth");
  EXPECT_NE(info.out.find("problems: none"), std::string::npos) << info.out;
}

// compare wires generation (into the cache) and the comparison; tiny scenes are too short for the
// 3 past + 6 future key frames of compare.yaml, so its rows report that they have no sample.
TEST(Cli, CompareGeneratesIntoTheCacheAndReportsEveryRow) {
  testing::TempDir dir;
  const std::string root = testing::projectRoot().string();
  const CliRun r = occloop("compare --synth-config " + root + "/configs/synth/tiny.yaml --config " + root +
                           "/configs/experiments/compare.yaml --cache " + (dir / "cache").string() + " --out " +
                           (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("default set " + (dir / "cache").string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("| Bbox GT | missing: no sample"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "summary.md"));
}

// train-gru on the tiny set: the validation loss falls epoch by epoch, a checkpoint and the L2
// table of argmin vs GRU-refined are written.
// train-gru on a tiny set of three scenes: two train, one of them held out to choose the epoch,
// one validates; the kept epoch is the one of the lowest selection loss, not validation loss.
TEST(Cli, TrainGruLowersTheLossAndSelectsOnHeldOutTrainingScenes) {
  testing::TempDir dir;
  const std::string root = testing::projectRoot().string();
  {
    std::ofstream cfg(dir / "train.yaml");
    cfg << "train_split: synth_train\nval_split: synth_val\nsamples: {past: 0, future: 6}\n"
        << "planner: " << root << "/configs/planners/stp3.yaml\nepochs: 4\nselection_fraction: 0.5\n";
    std::string tiny = testing::readText(testing::projectRoot() / "configs/synth/tiny.yaml");
    tiny.replace(tiny.find("scenes: 2"), 9, "scenes: 3");
    tiny.replace(tiny.find("val_fraction: 0.5"), 17, "val_fraction: 0.3");
    tiny += "sensor_rig: " + root + "/configs/sensors/nuscenes_rig.yaml\n";
    std::ofstream(dir / "tiny3.yaml") << tiny;
  }
  const CliRun r = occloop("train-gru --config " + (dir / "train.yaml").string() + " --synth-config " +
                           (dir / "tiny3.yaml").string() + " --cache " + (dir / "cache").string() + " --out " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("1 scenes of synth_train held out"), std::string::npos) << r.out;
  std::vector<double> val, selection;
  std::ifstream epochs(dir / "out" / "epochs.jsonl");
  for (std::string line; std::getline(epochs, line);) {
    const auto j = nlohmann::json::parse(line);
    val.push_back(j["val_loss"].get<double>());
    selection.push_back(j["selection_loss"].get<double>());
  }
  ASSERT_EQ(val.size(), 5u);
  EXPECT_LT(val.back(), val.front());
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "gru.pt"));
  const std::string summary = testing::readText(dir / "out" / "summary.md");
  EXPECT_NE(summary.find("| GRU-refined |"), std::string::npos);
  const auto best = std::min_element(selection.begin(), selection.end()) - selection.begin();
  EXPECT_NE(summary.find(fmt::format("epoch {} of 4", best)), std::string::npos) << summary;

  // One GRU per row, each with a planner file that names it.
  {
    std::ofstream cfg(dir / "rows.yaml");
    cfg << "train_split: synth_train\nval_split: synth_val\nsamples: {past: 0, future: 6}\nepochs: 1\nselection_fraction: 0.5\n"
        << "rows:\n  - {name: \"Bbox GT\", source: gt_boxes, rasterizer: boxes, planner: " << root << "/configs/planners/stp3.yaml}\n"
        << "  - {name: \"Seg\", source: gt_segmentation, rasterizer: segmentation, planner: " << root << "/configs/planners/stp3.yaml}\n";
  }
  const std::string common = " --synth-config " + (dir / "tiny3.yaml").string() + " --cache " + (dir / "cache").string();
  const CliRun rows = occloop("train-gru --config " + (dir / "rows.yaml").string() + common + " --out " + (dir / "rows").string());
  ASSERT_EQ(rows.code, 0) << rows.out;
  for (const char* model : {"Bbox_GT", "Seg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "rows" / model / "gru.pt")) << model;
    const std::string planner = testing::readText(dir / "rows" / model / "planner.yaml");
    EXPECT_NE(planner.find((dir / "rows" / model / "gru.pt").string()), std::string::npos) << planner;
    EXPECT_NE(planner.find("name: gru"), std::string::npos) << planner;
  }
  const std::string table = testing::readText(dir / "rows" / "summary.md");
  EXPECT_NE(table.find("| Bbox GT | "), std::string::npos) << table;
  EXPECT_NE(table.find("| Seg | "), std::string::npos) << table;
  // With the learned cost volume: trained first, the GRU on the argmin that includes it, both in
  // planner.yaml, the volume alone in planner_argmin.yaml; plan-viz plans with either.
  {
    std::ofstream cfg(dir / "volume.yaml");
    cfg << "train_split: synth_train\nval_split: synth_val\nsamples: {past: 0, future: 6}\nepochs: 1\nselection_fraction: 0.5\n"
        << "cost_volume: {train: true, epochs: 2, training: {loss: hinge}}\n"
        << "rows:\n  - {name: \"Bbox GT\", source: gt_boxes, rasterizer: boxes, planner: " << root << "/configs/planners/stp3.yaml}\n";
  }
  const CliRun volume = occloop("train-gru --config " + (dir / "volume.yaml").string() + common + " --out " + (dir / "volume").string());
  ASSERT_EQ(volume.code, 0) << volume.out;
  const auto model = dir / "volume" / "Bbox_GT";
  EXPECT_TRUE(std::filesystem::exists(model / "cost_volume.pt"));
  const std::string epochs_text = testing::readText(model / "volume_epochs.jsonl");
  EXPECT_EQ(std::count(epochs_text.begin(), epochs_text.end(), '\n'), 3) << epochs_text;
  const std::string with_both = testing::readText(model / "planner.yaml");
  EXPECT_NE(with_both.find("learned_volume"), std::string::npos) << with_both;
  EXPECT_NE(with_both.find((model / "cost_volume.pt").string()), std::string::npos) << with_both;
  EXPECT_NE(with_both.find((model / "gru.pt").string()), std::string::npos) << with_both;
  EXPECT_EQ(testing::readText(model / "planner_argmin.yaml").find("gru.pt"), std::string::npos);
  EXPECT_NE(testing::readText(model / "summary.md").find("| argmin with the learned cost volume |"), std::string::npos);
  EXPECT_NE(testing::readText(dir / "volume" / "summary.md").find("argmin + learned volume"), std::string::npos);
  std::filesystem::path set;  // the tiny set in the cache
  for (const auto& e : std::filesystem::directory_iterator(dir / "cache")) {
    if (e.path().filename().string().rfind("synth-", 0) == 0) set = e.path();
  }
  for (const char* planner : {"planner.yaml", "planner_argmin.yaml"}) {
    const CliRun viz = occloop("plan-viz --dataroot " + set.string() + " --version v1.0-synth --planner " +
                               (model / planner).string() + " --out " + (dir / "volume.png").string());
    EXPECT_EQ(viz.code, 0) << planner << ": " << viz.out;
  }

  // The pipeline in rows or flat, not both.
  std::ofstream(dir / "both.yaml") << "source: gt_occupancy\nrows:\n  - {name: A, source: gt_boxes}\n";
  const CliRun both = occloop("train-gru --config " + (dir / "both.yaml").string() + common + " --out " + (dir / "both").string());
  EXPECT_NE(both.code, 0);
  EXPECT_NE(both.out.find("not both"), std::string::npos) << both.out;
}

// learn-weights on the tiny set: a loadable planner config with the learned weights, and the open
// loop with hand-set and learned weights side by side.
TEST(Cli, LearnWeightsWritesAPlannerAndComparesItWithTheHandSetOne) {
  testing::TempDir dir;
  const std::string root = testing::projectRoot().string();
  {
    std::ofstream cfg(dir / "learn.yaml");
    cfg << "train_split: synth_train\nsamples: {past: 0, future: 6}\nplanner: " << root
        << "/configs/planners/stp3.yaml\nlearning: {max_iterations: 20, fixed_terms: [progress]}\n"
        << "evaluation: " << root << "/configs/experiments/compare.yaml\nevaluation_rows: [\"Bbox GT\"]\n";
  }
  const CliRun r = occloop("learn-weights --config " + (dir / "learn.yaml").string() + " --synth-config " + root +
                           "/configs/synth/tiny.yaml --cache " + (dir / "cache").string() + " --out " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "planner_learned.yaml"));
  const std::string summary = testing::readText(dir / "out" / "summary.md");
  EXPECT_NE(summary.find("| Bbox GT, learned weights |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| Bbox GT, hand-set weights |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| progress | 0.5 | 0.5 |"), std::string::npos) << summary;  // fixed
  // A fixed term the planner has not is refused before any example is built.
  {
    std::ofstream cfg(dir / "nope.yaml");
    cfg << "train_split: synth_train\nsamples: {past: 0, future: 6}\nplanner: " << root
        << "/configs/planners/stp3.yaml\nlearning: {fixed_terms: [nope]}\n";
  }
  const CliRun nope = occloop("learn-weights --config " + (dir / "nope.yaml").string() + " --synth-config " + root +
                              "/configs/synth/tiny.yaml --cache " + (dir / "cache").string() + " --out " + (dir / "out2").string());
  EXPECT_NE(nope.code, 0);
  EXPECT_NE(nope.out.find("fixed_terms names 'nope'"), std::string::npos) << nope.out;
  EXPECT_NE(nope.out.find("safety"), std::string::npos) << nope.out;  // the planner's terms listed
  // plan-viz takes only the class subsets there are.
  const CliRun classes = occloop("plan-viz --classes bogus --out " + (dir / "x.png").string());
  EXPECT_NE(classes.code, 0);
  EXPECT_NE(classes.out.find("bogus"), std::string::npos) << classes.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

TEST(Cli, ConvertOccRoundTripsOcc3dThroughOpenOccV1) {
  const auto root = testing::fixture("occ3d-1frame");
  if (!root) GTEST_SKIP() << testing::fixtureMissingMessage("occ3d-1frame");
  testing::TempDir dir;
  const CliRun to_v1 = occloop("convert-occ " + (*root / "labels.npz").string() + " " + (dir / "v1").string() +
                            " --to openocc_v1 --scene scene-0001 --sample tok");
  ASSERT_EQ(to_v1.code, 0) << to_v1.out;
  EXPECT_NE(to_v1.out.find("169 voxels of Occ3D class 'others'"), std::string::npos) << to_v1.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "v1" / "scene-0001" / "tok_occ.npy"));
  const CliRun back = occloop("convert-occ " + (dir / "v1").string() + " " + (dir / "back.npz").string() + " --to occ3d");
  ASSERT_EQ(back.code, 0) << back.out;
  const OccupancyVolume original = readOcc3d(*root / "labels.npz");
  const OccupancyVolume result = readOcc3d(dir / "back.npz");
  std::int64_t differ = 0;
  for (std::size_t i = 0; i < original.labels().size(); ++i) {
    if (original.labels()[i] != occ3d::kOthers) differ += original.labels()[i] != result.labels()[i];
  }
  EXPECT_EQ(differ, 0);
  // Explicit resampling onto the OpenOcc v1 grid keeps the occupied structure.
  const CliRun resampled = occloop("convert-occ " + (*root / "labels.npz").string() + " " + (dir / "rs").string() +
                                " --to openocc_v1 --resample-to openocc_v1 --transform 0,0,0,0");
  ASSERT_EQ(resampled.code, 0) << resampled.out;
  const OccupancyVolume rs = readOccupancyFile(dir / "rs");
  EXPECT_TRUE(rs.spec().sameGrid(VoxelGridSpec::preset("openocc_v1")));
  EXPECT_GT(rs.numOccupied(), 10000);
  const CliRun png = occloop("render-occ " + (*root / "labels.npz").string() + " --out " + (dir / "occ.png").string());
  ASSERT_EQ(png.code, 0) << png.out;
  EXPECT_EQ(readPng(dir / "occ.png").width, 800);
  const CliRun bad = occloop("convert-occ " + (dir / "nothing.npz").string() + " " + (dir / "x").string() + " --to occ3d");
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.out.find("nothing.npz"), std::string::npos) << bad.out;
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

// The same scenario and seed give byte-identical results in two processes (no timing is stored in
// results.jsonl or the episode series); a malformed scenario stops with its file and key, and
// nothing is written as a result.
TEST(Cli, ClosedLoopIsDeterministicAcrossProcessesAndRejectsMalformedScenarios) {
  testing::TempDir dir;
  const auto root = testing::projectRoot();
  const std::string exp = (root / "configs/experiments/closedloop_default.yaml").string();
  const std::string scenario = (root / "scenarios/stopped_vehicle.yaml").string();
  for (const char* out : {"a", "b"}) {
    const CliRun r = occloop("closedloop --config " + exp + " --scenario " + scenario + " --row 'Bbox GT' --out " +
                             (dir / out).string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("| Bbox GT | 1 |"), std::string::npos) << r.out;
  }
  EXPECT_EQ(testing::readText(dir / "a/results.jsonl"), testing::readText(dir / "b/results.jsonl"));
  EXPECT_EQ(testing::readText(dir / "a/episodes/stopped_vehicle/Bbox_GT.jsonl"),
            testing::readText(dir / "b/episodes/stopped_vehicle/Bbox_GT.jsonl"));
  const CliRun redraw = occloop("render-episode " + (dir / "a").string());
  EXPECT_EQ(redraw.code, 0) << redraw.out;
  EXPECT_NE(redraw.out.find("1 episode pictures"), std::string::npos) << redraw.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "a/episodes/stopped_vehicle/Bbox_GT.bev.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "a/episodes/stopped_vehicle/roads.json"));

  testing::writeText(dir / "bad.yaml", testing::readText(scenario) + "ego_speed: 3\n");
  const CliRun bad = occloop("closedloop --config " + exp + " --scenario " + (dir / "bad.yaml").string() +
                             " --out " + (dir / "c").string());
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("bad.yaml:"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("unknown key 'ego_speed'"), std::string::npos) << bad.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "c/results.jsonl"));
}

// The closed loop on logs as a user runs it: --dataroot picks the logs experiment, drives the
// logged scenes, and refuses the SUMO-only options beside it.
TEST(Cli, ClosedLoopOnLogsDrivesTheLoggedScenes) {
  testing::TempDir dir;
  const auto root = testing::projectRoot();
  const CliRun set = occloop("synth --config " + (root / "configs/synth/tiny.yaml").string() + " --out " + (dir / "set").string());
  ASSERT_EQ(set.code, 0) << set.out;
  const CliRun r = occloop("closedloop --dataroot " + (dir / "set").string() + " --split all --row 'Log future' --out " +
                           (dir / "logs").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("| Log future | 2 |"), std::string::npos) << r.out;
  const CliRun both = occloop("closedloop --dataroot " + (dir / "set").string() + " --scenario " +
                              (root / "scenarios/stopped_vehicle.yaml").string() + " --out " + (dir / "x").string());
  EXPECT_NE(both.code, 0);
  EXPECT_NE(both.out.find("excludes"), std::string::npos) << both.out;
}

// openloop --pdms: NAVSIM's PDMS and EPDMS of the open loop's own rows on its key frames, with a
// PDMS experiment's constants, beside L2 and collision in the open loop's summary.md.
TEST(Cli, OpenLoopWithPdmsScoresTheSameRowsOnTheSameKeyFrames) {
  testing::TempDir dir;
  const auto root = testing::projectRoot();
  const CliRun set = occloop("synth --config " + (root / "configs/synth/tiny.yaml").string() + " --out " + (dir / "set").string());
  ASSERT_EQ(set.code, 0) << set.out;
  testing::writeText(dir / "open.yaml", "split: all\nsamples: {past: 0}\nbootstrap: 20\nrows:\n  - {name: \"Log future\", planner: " +
                                            (root / "configs/planners/log_future.yaml").string() + "}\n  - {name: \"Stop\", planner: " +
                                            (root / "configs/planners/stop.yaml").string() + "}\n");
  const CliRun r = occloop("openloop --config " + (dir / "open.yaml").string() + " --dataroot " + (dir / "set").string() +
                           " --out " + (dir / "out").string() + " --pdms " + (root / "configs/experiments/pdms_logs.yaml").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("NAVSIM's PDM score of these rows"), std::string::npos) << r.out;
  const std::string md = testing::readText(dir / "out" / "summary.md");
  EXPECT_NE(md.find("| Log future |"), std::string::npos);
  EXPECT_NE(md.find("(2) |"), std::string::npos) << "PDMS on the open loop's two samples: " << md;
  EXPECT_NE(md.find("EPDMS"), std::string::npos);
  const auto summary = nlohmann::json::parse(testing::readText(dir / "out" / "pdms" / "summary.json"));
  ASSERT_EQ(summary.size(), 2u) << "the open loop's rows, not the PDMS experiment's";
  EXPECT_EQ(summary[0]["row"], "Log future");
  EXPECT_GT(summary[0]["score"].get<double>(), summary[1]["score"].get<double>()) << "the log future beats standing still";
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

// The trivial baselines as a user runs them: baseline-occ fits on the tiny set's training scene
// and writes one prediction for each validation frame; eval-occ scores it, with its per-scene
// numbers (one validation scene: no interval, reported as null).
TEST(Cli, BaselineOccPredictsEveryFrameForEvalOcc) {
  testing::TempDir dir;
  const auto root = testing::projectRoot();
  const CliRun set = occloop("synth --config " + (root / "configs/synth/tiny.yaml").string() + " --out " + (dir / "set").string());
  ASSERT_EQ(set.code, 0) << set.out;
  const auto occ = dir / "set" / "occupancy" / "openocc_v1";
  const CliRun fit = occloop("baseline-occ --kind majority --train " + (occ / "occ_gt_train.json").string() + " --gt " +
                             (occ / "occ_gt_val.json").string() + " --out " + (dir / "majority").string());
  ASSERT_EQ(fit.code, 0) << fit.out;
  const auto pred = dir / "majority" / "openocc_v1" / "occ_pred.json";
  EXPECT_EQ(readOpenOccIndex(pred).entries.size(), readOpenOccIndex(occ / "occ_gt_val.json").entries.size());
  const CliRun eval = occloop("eval-occ --gt " + (occ / "occ_gt_val.json").string() + " --pred " + pred.string() + " --out " +
                              (dir / "eval").string());
  ASSERT_EQ(eval.code, 0) << eval.out;
  EXPECT_NE(eval.out.find("## Over scenes"), std::string::npos) << eval.out;
  const auto j = nlohmann::json::parse(testing::readText(dir / "eval" / "occupancy_metrics.json"));
  const auto& scenes = j["camera_mask"]["intervals_over_scenes"];
  EXPECT_EQ(scenes["scenes"].get<int>(), 1);
  EXPECT_TRUE(scenes["miou"][0].is_null());
  EXPECT_EQ(j["camera_mask"]["per_scene"].size(), 1u);
  EXPECT_GT(j["camera_mask"]["iou_geo"].get<double>(), 5.0);  // the prior knows the road
  // The ground truth against the baseline, paired by scene: IoU_geo 100 against the baseline's.
  const CliRun paired = occloop("eval-occ --gt " + (occ / "occ_gt_val.json").string() + " --pred " +
                                (occ / "occ_gt_val.json").string() + " --against " + pred.string() + " --out " +
                                (dir / "paired").string());
  ASSERT_EQ(paired.code, 0) << paired.out;
  EXPECT_NE(paired.out.find("## Against " + pred.string()), std::string::npos) << paired.out;
  const auto against = nlohmann::json::parse(testing::readText(dir / "paired" / "occupancy_metrics.json"))["against"];
  EXPECT_NEAR(against["iou_geo_difference"].get<double>(), 100.0 - j["camera_mask"]["iou_geo"].get<double>(), 1e-6);
  EXPECT_EQ(against["scenes_iou_geo_higher"].get<int>(), 1);
  EXPECT_TRUE(against["iou_geo_interval"][0].is_null());  // one scene: no interval
  const CliRun bad = occloop("baseline-occ --kind median --train " + (occ / "occ_gt_train.json").string() + " --gt " +
                             (occ / "occ_gt_val.json").string() + " --out " + (dir / "x").string());
  EXPECT_NE(bad.code, 0);
}

}  // namespace
}  // namespace occloop
