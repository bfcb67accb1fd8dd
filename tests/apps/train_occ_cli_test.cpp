// train-occ as a user runs it, on the tiny synthetic set (six cameras at 200 x 112, exact
// occupancy): epochs recorded, a checkpoint, curves, validation metrics; a second run resumes, and
// so does one killed with SIGKILL, to the same weights; a config inconsistent with itself names the
// file and key.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/formats/bev_segmentation_io.hpp"
#include "core/formats/occupancy_io.hpp"
#include "perception/metrics/detection_io.hpp"
#include "perception/occnet/data_parallel.hpp"
#include "perception/occnet/occ_trainer.hpp"
#include "tests/apps/cli_run.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {
using testing::occloop;

// The tiny OccNet config trained for `epochs` on a few frames of the tiny set, the loss logged
// every step.
std::string tinyTraining(int epochs) {
  std::string cfg = testing::readText(testing::projectRoot() / "configs/perception/occnet_tiny_v1.yaml");
  cfg.replace(cfg.find("epochs: 6"), 9, "epochs: " + std::to_string(epochs));
  cfg.replace(cfg.find("  queue: 2\n"), 11, "  queue: 2\n  max_train_frames: 3\n  max_val_frames: 2\n");
  cfg.replace(cfg.find("  min_lr_ratio: 0.001\n"), 22, "  min_lr_ratio: 0.001\n  loss_log_steps: 1\n");
  return cfg;
}

// Weights of two runs' checkpoints are equal, parameter by parameter.
void expectSameWeights(const std::filesystem::path& a_file, const std::filesystem::path& b_file) {
  OccNet a = loadOccNetCheckpoint(a_file);
  OccNet b = loadOccNetCheckpoint(b_file);
  const auto pa = a->named_parameters(), pb = b->named_parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (const auto& p : pa) EXPECT_TRUE(torch::equal(p.value(), pb[p.key()])) << p.key();
}

// The same two-epoch training killed with SIGKILL once its first epoch is saved, then run
// again: it resumes from resume.pt and ends with the weights of the uninterrupted run (`whole`).
void expectAKilledRunResumesToTheSameWeights(const testing::TempDir& dir, std::string common,
                                             const std::filesystem::path& whole) {
  const std::string killed = (dir / "killed").string();
  common.replace(common.find(" --out "), std::string::npos, " --out " + killed);
  const std::string args = "train-occ --config " + (dir / "two.yaml").string() + common;
  const pid_t pid = testing::startOccloop(args, dir / "killed.log");
  const auto resume = std::filesystem::path(killed) / "resume.pt";  // the first epoch saved whole
  for (int k = 0; k < 6000 && !std::filesystem::exists(resume); ++k) usleep(20000);
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  const int status = testing::finishOccloop(pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before the kill: " << testing::readText(dir / "killed.log");
  const auto again = occloop(args);
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("resuming after epoch 1"), std::string::npos) << again.out;
  expectSameWeights(whole, std::filesystem::path(killed) / "model.pt");
}

TEST(TrainOccCli, TrainsRecordsAndResumes) {
  testing::TempDir dir;
  const std::string root = testing::projectRoot().string();
  testing::writeText(dir / "two.yaml", tinyTraining(2));
  const std::string common = " --synth-config " + root + "/configs/synth/tiny.yaml --cache " + (dir / "cache").string() +
                             " --out " + (dir / "out").string();
  const auto r = occloop("train-occ --config " + (dir / "two.yaml").string() + common);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("3 training frames"), std::string::npos) << r.out;
  for (const char* f : {"model.pt", "model.pt.yaml", "resume.pt", "curves.png", "epochs.jsonl", "config.resolved.yaml"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  }
  std::vector<nlohmann::json> epochs;
  std::ifstream in(dir / "out" / "epochs.jsonl");
  for (std::string line; std::getline(in, line);) epochs.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(epochs.size(), 2u);
  ASSERT_TRUE(epochs[1].contains("val"));
  EXPECT_TRUE(epochs[1]["val"]["segmentation_iou"].contains("drivable_area")) << epochs[1].dump();
  EXPECT_TRUE(epochs[1]["val"].contains("detection_map")) << epochs[1].dump();
  EXPECT_GT(epochs[0]["loss"].get<double>(), 0.0);
  EXPECT_GT(epochs[0]["loss_detection"].get<double>(), 0.0);
  expectAKilledRunResumesToTheSameWeights(dir, common, dir / "out" / "model.pt");
  // Three epochs asked for: the run resumes after the two done and adds one.
  testing::writeText(dir / "three.yaml", tinyTraining(3));
  const auto again = occloop("train-occ --config " + (dir / "three.yaml").string() + common);
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("resuming after epoch 2"), std::string::npos) << again.out;
  EXPECT_EQ(again.out.find("epoch 1/3:"), std::string::npos) << again.out;
  EXPECT_EQ(testing::readText(dir / "out" / "epochs.jsonl").find(epochs[0].dump()), 0u);
  // Another model config in the same folder: resume.pt refuses it, naming the key.
  std::string wider = tinyTraining(3);
  wider.replace(wider.find("ffn_dims: 128"), 13, "ffn_dims: 256");
  testing::writeText(dir / "wider.yaml", wider);
  const auto refused = occloop("train-occ --config " + (dir / "wider.yaml").string() + common);
  EXPECT_NE(refused.code, 0);
  EXPECT_NE(refused.out.find("model.encoder.ffn_dims: 256 here, 128 in the checkpoint"), std::string::npos) << refused.out;
}

// --stop-after-steps 2 stops within the epoch with a resume point; run again, the epoch goes on
// from its third step and ends with the uninterrupted run's weights and losses. With the state
// carried in streams, foreground priority and class balance, a run trains to its end too.
TEST(TrainOccCli, StopsAfterStepsAndResumesWithinTheEpoch) {
  testing::TempDir dir;
  const std::string root = testing::projectRoot().string();
  testing::writeText(dir / "one.yaml", tinyTraining(1));
  const std::string common = " --config " + (dir / "one.yaml").string() + " --synth-config " + root +
                             "/configs/synth/tiny.yaml --cache " + (dir / "cache").string();
  const auto whole = occloop("train-occ" + common + " --out " + (dir / "whole").string());
  ASSERT_EQ(whole.code, 0) << whole.out;
  const auto stopped = occloop("train-occ" + common + " --out " + (dir / "sliced").string() + " --stop-after-steps 2");
  ASSERT_EQ(stopped.code, 0) << stopped.out;
  EXPECT_NE(stopped.out.find("stopped after 2 steps"), std::string::npos) << stopped.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "sliced" / "epochs.jsonl"));
  const std::string two_steps = testing::readText(dir / "sliced" / "steps.jsonl");
  EXPECT_EQ(std::count(two_steps.begin(), two_steps.end(), '\n'), 2) << two_steps;
  const auto resumed = occloop("train-occ" + common + " --out " + (dir / "sliced").string());
  ASSERT_EQ(resumed.code, 0) << resumed.out;
  EXPECT_NE(resumed.out.find("resuming after epoch 0 and 2 steps of the next"), std::string::npos) << resumed.out;
  expectSameWeights(dir / "whole" / "model.pt", dir / "sliced" / "model.pt");
  const auto loss = [&](const char* run) {
    return nlohmann::json::parse(testing::readText(dir / run / "epochs.jsonl"))["loss"].get<double>();
  };
  EXPECT_DOUBLE_EQ(loss("whole"), loss("sliced"));
  // The per-step losses too (steps.jsonl, a window of one step): the resumed run's are the whole run's.
  const std::string steps = testing::readText(dir / "whole" / "steps.jsonl");
  EXPECT_EQ(std::count(steps.begin(), steps.end(), '\n'), 3) << steps;
  EXPECT_EQ(testing::readText(dir / "sliced" / "steps.jsonl"), steps);
  std::string streams = tinyTraining(1);
  streams.replace(streams.find("  queue: 2\n"), 11,
                  "  queue: 2\n  temporal: streams\n  streams: 2\n  resample: foreground_priority\n");
  streams.replace(streams.find("  grad_clip: 35\n"), 16,
                  "  grad_clip: 35\n  losses: {occupancy_class_balance: inverse_sqrt_frequency, segmentation_pos_weight: [1, 2, 4, 4]}\n");
  testing::writeText(dir / "streams.yaml", streams);
  const auto r = occloop("train-occ --config " + (dir / "streams.yaml").string() + common.substr(common.find(" --synth-config")) +
                         " --out " + (dir / "streams").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("occupancy class weights"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "streams" / "model.pt"));
}

TEST(TrainOccCli, InconsistentConfigsNameTheFileAndKey) {
  testing::TempDir dir;
  std::string cfg = tinyTraining(1);
  cfg.replace(cfg.find("spatial_points: 8"), 17, "spatial_points: 6");
  testing::writeText(dir / "bad.yaml", cfg);
  const auto r = occloop("train-occ --config " + (dir / "bad.yaml").string() + " --dataroot " + (dir / "none").string() +
                         " --out " + (dir / "out").string());
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("bad.yaml: model.encoder.spatial_points: must be a multiple of encoder.anchors"), std::string::npos)
      << r.out;
  cfg = tinyTraining(1);
  cfg.replace(cfg.find("decoder: {z: [2, 4, 8]"), 22, "decoder: {z: [2, 4]");
  testing::writeText(dir / "stages.yaml", cfg);
  const auto c = occloop("train-occ --config " + (dir / "stages.yaml").string() + " --dataroot " + (dir / "none").string() +
                         " --out " + (dir / "out").string());
  EXPECT_NE(c.out.find("stages.yaml: model.decoder: z and channels need one entry per stage"), std::string::npos) << c.out;
}

// train.calibrate_free_score: the last validation scores every candidate from the same forward
// passes (the one at the config's own free score gives the validation's all-voxel figures), and
// model.pt.yaml carries the chosen one; calibrate-occ on that checkpoint finds the same sweep.
// train.init_from then starts a model with heads.upsample from it, naming what is new.
TEST(TrainOccCli, CalibratesTheFreeScoreAndFineTunesFromTheCheckpoint) {
  testing::TempDir dir;
  const std::string root = testing::projectRoot().string();
  std::string cfg = tinyTraining(1);
  cfg += "  calibrate_free_score: {candidates: [0.005, 0.25, 0.6], objective: sum}\n";
  testing::writeText(dir / "calibrated.yaml", cfg);
  const std::string data = " --synth-config " + root + "/configs/synth/tiny.yaml --cache " + (dir / "cache").string();
  const auto r = occloop("train-occ --config " + (dir / "calibrated.yaml").string() + data + " --out " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("free score calibration (all voxels; best sum)"), std::string::npos) << r.out;
  const auto val = nlohmann::json::parse(testing::readText(dir / "out" / "epochs.jsonl"))["val"];
  const auto& sweep = val.at("free_score_sweep");
  ASSERT_EQ(sweep.size(), 3u);
  EXPECT_EQ(sweep[1]["free_score"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(sweep[1]["miou"].get<double>(), val["miou_all_voxels"].get<double>());
  EXPECT_DOUBLE_EQ(sweep[1]["iou_geo"].get<double>(), val["iou_geo_all_voxels"].get<double>());
  EXPECT_GT(sweep[0]["relative_density"].get<double>(), sweep[2]["relative_density"].get<double>());
  const double chosen = val.at("free_score").get<double>();
  EXPECT_EQ(loadOccNetCheckpoint(dir / "out" / "model.pt")->config().heads.free_score, chosen);
  const auto c = occloop("calibrate-occ --config " + (dir / "calibrated.yaml").string() + data + " --checkpoint " +
                         (dir / "out" / "model.pt").string() + " --out " + (dir / "cal").string());
  ASSERT_EQ(c.code, 0) << c.out;
  const auto cal = nlohmann::json::parse(testing::readText(dir / "cal" / "calibration.json"));
  EXPECT_EQ(cal["free_score"].get<double>(), chosen);
  EXPECT_EQ(cal["candidates"], sweep);
  EXPECT_EQ(loadOccNetCheckpoint(dir / "cal" / "model.pt")->config().heads.free_score, chosen);
  const auto none = occloop("calibrate-occ --config " + root + "/configs/perception/occnet_tiny_v1.yaml" + data +
                            " --checkpoint " + (dir / "out" / "model.pt").string() + " --out " + (dir / "none").string());
  EXPECT_NE(none.code, 0);
  EXPECT_NE(none.out.find("train.calibrate_free_score.candidates"), std::string::npos) << none.out;
  std::string fine = tinyTraining(1);
  fine.replace(fine.find("occupancy: [8, 50, 50]"), 22, "occupancy: [16, 100, 100]");
  fine.replace(fine.find("free_score: 0.25,"), 17, "free_score: 0.25, upsample: [2, 2, 2],");
  fine += "  init_from: " + (dir / "out" / "model.pt").string() + "\n";
  testing::writeText(dir / "fine.yaml", fine);
  const auto f = occloop("train-occ --config " + (dir / "fine.yaml").string() + data + " --out " + (dir / "fine").string());
  ASSERT_EQ(f.code, 0) << f.out;
  EXPECT_NE(f.out.find("new: occupancy_upsample.linear.weight, occupancy_upsample.linear.bias"), std::string::npos) << f.out;
  EXPECT_EQ(loadOccNetCheckpoint(dir / "fine" / "model.pt")->config().heads.upsample, (std::array<int64_t, 3>{2, 2, 2}));
}

// --backend nccl is refused before any process starts: on a CPU device always, and on a build
// without NCCL (Debian's libtorch has none) naming the CMake switch.
TEST(TrainOccCli, NcclBackendNeedsAnNcclBuildAndCuda) {
  testing::TempDir dir;
  const std::string root = testing::projectRoot().string();
  const std::string common = " --config " + root + "/configs/perception/occnet_tiny_v1.yaml --dataroot " +
                             (dir / "none").string() + " --out " + (dir / "out").string() + " --processes 2 --backend nccl";
  const auto cpu = occloop("train-occ" + common);
  EXPECT_NE(cpu.code, 0);
  const std::string expected = ncclAvailable() ? "NCCL reduces GPU tensors; add --device cuda" : "-DOCCLOOP_NCCL=ON";
  EXPECT_NE(cpu.out.find(expected), std::string::npos) << cpu.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "rank0.log"));
  const auto bad = occloop("train-occ" + common.substr(0, common.find(" --backend")) + " --backend mpi");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("--backend"), std::string::npos) << bad.out;
  EXPECT_EQ(collectiveBackendNamed("gloo"), CollectiveBackend::gloo);
  EXPECT_THROW(collectiveBackendNamed("mpi"), std::invalid_argument);
}

// Data-parallel training: two Gloo processes with one frame each of a batch of two take the
// step that one process takes on the whole batch. Each sample's forward and backward are the same
// computation in both runs, the loss divisors are the batch's counts in both, and the gradient is
// the sum of the two samples' either way, so the weights agree to float rounding (stated
// tolerance: 1e-6 absolute on every weight).
TEST(TrainOccCli, TwoGlooProcessesMatchOneWithTheWholeBatch) {
  testing::TempDir dir;
  const std::string root = testing::projectRoot().string();
  std::string cfg = tinyTraining(1);
  cfg.replace(cfg.find("max_train_frames: 3"), 19, "max_train_frames: 2");
  cfg.replace(cfg.find("batch_size: 1"), 13, "batch_size: 2");
  testing::writeText(dir / "batch2.yaml", cfg);
  const std::string common = " --config " + (dir / "batch2.yaml").string() + " --synth-config " + root +
                             "/configs/synth/tiny.yaml --cache " + (dir / "cache").string() + " --threads 1";
  const auto one = occloop("train-occ" + common + " --out " + (dir / "one").string());
  ASSERT_EQ(one.code, 0) << one.out;
  const auto two = occloop("train-occ" + common + " --processes 2 --out " + (dir / "two").string());
  ASSERT_EQ(two.code, 0) << two.out;
  EXPECT_NE(two.out.find("over 2 processes"), std::string::npos) << two.out;
  OccNet a = loadOccNetCheckpoint(dir / "one" / "model.pt"), b = loadOccNetCheckpoint(dir / "two" / "model.pt");
  OccNet start(a->config());  // to check that the step moved the weights at all
  const auto pa = a->named_parameters(), pb = b->named_parameters();
  double max_diff = 0.0;
  for (const auto& p : pa) max_diff = std::max(max_diff, (p.value() - pb[p.key()]).abs().max().item<double>());
  EXPECT_LE(max_diff, 1e-6);
  const auto head = "occupancy_head.mlp.7.bias";
  EXPECT_GT((pa[head] - start->named_parameters()[head]).abs().max().item<double>(), 1e-5);
}

// A checkpoint trained a step on the tiny set runs on the real six-camera nuScenes frame (1600 x
// 900 images, real calibration): a valid OpenOcc v1 index and files on the openocc_v1 grid, the
// Occ3D layout, the BEV segmentation with its index, and detections that eval-det scores.
TEST(TrainOccCli, InferenceOnTheRealFixtureFrameWritesValidFiles) {
  const auto fixture = testing::fixture("nuscenes-1frame");
  if (!fixture) GTEST_SKIP() << testing::fixtureMissingMessage("nuscenes-1frame");
  testing::TempDir dir;
  const std::string root = testing::projectRoot().string();
  std::string cfg = tinyTraining(1);
  cfg.replace(cfg.find("max_train_frames: 3"), 19, "max_train_frames: 1");
  testing::writeText(dir / "one.yaml", cfg);
  const auto trained = occloop("train-occ --config " + (dir / "one.yaml").string() + " --synth-config " + root +
                               "/configs/synth/tiny.yaml --cache " + (dir / "cache").string() + " --out " +
                               (dir / "model").string());
  ASSERT_EQ(trained.code, 0) << trained.out;
  const auto r = occloop("infer --checkpoint " + (dir / "model" / "model.pt").string() + " --dataroot " +
                         fixture->string() + " --version v1.0-mini --split all --out " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("infer: 1 frames of 1 scenes"), std::string::npos) << r.out;
  const auto index_file = dir / "out" / "openocc_v1" / "occ_pred.json";
  const OpenOccIndex index = readOpenOccIndex(index_file);
  ASSERT_EQ(index.entries.size(), 1u);
  EXPECT_EQ(index.entries[0].sample_token, "ca9a282c9e77460f8360f564131a8af5");
  const OccupancyVolume v = readOpenOccV1Entry(index_file, index, index.entries[0]);
  EXPECT_EQ(v.spec().dims, Eigen::Vector3i(200, 200, 16));
  EXPECT_EQ(v.frame(), VolumeFrame::Lidar);
  EXPECT_TRUE(v.hasFlow());
  const auto occ3d = readOcc3d(dir / "out" / "occ3d" / "scene-fixture" / "ca9a282c9e77460f8360f564131a8af5" / "labels.npz");
  EXPECT_EQ(occ3d.scheme(), ClassScheme::Occ3D);
  const auto seg = readBevSegmentationIndex(dir / "out" / "segmentation" / "index.json");
  ASSERT_EQ(seg.samples.size(), 1u);
  EXPECT_EQ(seg.layers.size(), 4u);
  EXPECT_EQ(seg.grid.nx, 100);
  // The detections: a nuScenes results file of the frame's 100 best, in the global frame (the
  // frame's ego is near (411, 1181) m), which eval-det scores against the frame's annotations.
  const EvalBoxes dets = readDetectionResults(dir / "out" / "detections.json", {});
  ASSERT_EQ(dets.sampleTokens(), (std::vector<std::string>{"ca9a282c9e77460f8360f564131a8af5"}));
  ASSERT_EQ(dets.at(dets.sampleTokens()[0]).size(), 100u);
  EXPECT_GT(dets.at(dets.sampleTokens()[0])[0].translation.x(), 300.0);
  const auto eval = occloop("eval-det --dataroot " + fixture->string() + " --version v1.0-mini --split all --results " +
                            (dir / "out" / "detections.json").string() + " --out " + (dir / "det").string());
  ASSERT_EQ(eval.code, 0) << eval.out;
  EXPECT_NE(eval.out.find("| car |"), std::string::npos) << eval.out;
  const auto metrics = nlohmann::json::parse(testing::readText(dir / "det" / "detection_metrics.json"));
  EXPECT_GE(metrics["nd_score"].get<double>(), 0.0);
  EXPECT_GT(metrics["classes"]["car"]["gt_boxes"].get<int>(), 0);
  // A results file that lacks the split's sample is refused, naming it.
  testing::writeText(dir / "empty.json", R"({"meta": {}, "results": {}})");
  const auto refused = occloop("eval-det --dataroot " + fixture->string() + " --version v1.0-mini --split all --results " +
                               (dir / "empty.json").string() + " --out " + (dir / "det2").string());
  EXPECT_NE(refused.code, 0);
  EXPECT_NE(refused.out.find("no entry for sample ca9a282c9e77460f8360f564131a8af5"), std::string::npos) << refused.out;
}

}  // namespace
}  // namespace occloop
