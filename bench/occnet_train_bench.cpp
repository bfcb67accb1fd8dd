// The milliseconds of an OccNet-family training step by part: the data (images, targets), the
// history frames, each forward part of the model, the losses with the detection matching,
// backward and the optimizer, after one untimed step; on a made-up frame (random images of a
// ring of six cameras, ground, eight cars and their boxes) or on a dataroot's training frames
// with the data reading. --profile traces one more step's operators (chrome://tracing).
//
//   occloop_bench_occnet_train --steps 6 [--dataroot DIR] [--threads 2] configs/perception/occnet_tiny_v2.yaml

#include <torch/csrc/autograd/profiler_legacy.h>
#include <torch/torch.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "bench/occnet_bench_support.hpp"
#include "core/classes/class_tables.hpp"
#include "perception/occnet/occ_trainer.hpp"

namespace {
using namespace occloop;
using bench::cameraRing;

// A made-up training sample on the config's grids: random images of the camera ring, ground in
// the lowest layers, eight cars (voxel blocks, box footprints and boxes), drivable area in front.
OccBatch madeUpBatch(const OccExperimentConfig& config) {
  const auto& c = config.model;
  const int64_t h = c.input.image_size[0], w = c.input.image_size[1];
  auto input = [&](int64_t i) {
    OccNetInput in;
    in.images = torch::randn({1, c.cameras(), 3, h, w});
    in.img_from_frame = cameraRing(c.cameras(), h, w);
    in.world_from_frame = torch::eye(4).unsqueeze(0);
    in.world_from_frame[0][0][3] = static_cast<double>(i);  // 1 m a frame forwards
    return in;
  };
  OccBatch batch;
  batch.history.emplace_back();
  for (int64_t q = 0; q + 1 < config.data.queue; ++q) batch.history.back().push_back(input(q));
  batch.inputs.push_back(input(config.data.queue - 1));
  const auto& d = c.grid.occupancy;  // Z, H, W
  auto& t = batch.targets;
  t.labels = torch::full({1, d[0], d[1], d[2]}, c.heads.classes, torch::kInt64);
  t.labels.narrow(1, 0, std::max<int64_t>(1, d[0] / 4)).fill_(openocc::kDriveableSurface);
  t.flow = torch::zeros({1, 2, d[0], d[1], d[2]});
  t.segmentation = torch::zeros({1, c.heads.segmentation_classes, c.grid.segmentation[0], c.grid.segmentation[1]});
  if (c.heads.segmentation_classes > 0) t.segmentation.select(1, 0).narrow(1, 0, c.grid.segmentation[1] / 2).fill_(1);
  std::vector<Box3D> boxes;
  for (int k = 0; k < 8; ++k) {
    Box3D b;
    b.center = {-30.0 + 8.0 * k, k % 2 ? 5.0 : -5.0, -1.0};
    b.size = {4.5, 1.9, 1.6};
    b.category = "vehicle.car";
    boxes.push_back(b);
    const int64_t x = (k * d[2]) / 10 + d[2] / 10, y = k % 2 ? d[1] / 2 + 2 : d[1] / 2 - 3;
    t.labels.narrow(1, d[0] / 4, std::max<int64_t>(1, d[0] / 4)).narrow(2, y, 1).narrow(3, x, 2).fill_(openocc::kCar);
  }
  if (c.heads.detection.queries > 0) t.detection.push_back(detectionTargets(boxes, c.grid.range));
  return batch;
}

// --steps: one untimed step, then `steps` timed ones; milliseconds a step by part.
void timeTrainSteps(const OccExperimentConfig& config, int steps, const torch::Device& device, const std::string& dataroot,
                    const std::string& profile) {
  OccTrainer trainer(config, device);
  std::optional<nuscenes::Dataset> ds;
  std::optional<OccFrameSet> set;
  if (!dataroot.empty()) {
    ds = nuscenes::Dataset::load(dataroot, config.data.version);
    std::vector<std::string> scenes;
    for (const auto& scene : ds->tables().scene) scenes.push_back(scene.name);
    set = OccFrameSet::build(*ds, std::filesystem::path(dataroot) / config.data.train_occupancy_index, scenes,
                             config.model.input.channels, steps + config.data.queue + 1,
                             volumeFrameFromString(config.model.grid.frame));
  }
  OccBatch made_up = set ? OccBatch{} : madeUpBatch(config);
  PartTimes times;
  times.synchronize_cuda = device.is_cuda();
  for (int i = 0; i <= steps; ++i) {
    PartTimes* timed = i == 0 ? nullptr : &times;  // the first step warms up
    trainer.setPartTimes(timed);
    const std::size_t frame = set ? std::min(set->size() - 1, static_cast<std::size_t>(i + config.data.queue)) : 0;
    made_up.frames = {static_cast<std::size_t>(i) + 1};  // data.temporal streams: each step's state the last one's
    made_up.previous = {i};
    made_up.has_next = {true};
    const OccBatch batch = set ? trainer.prepare(*set, {frame}, timed) : made_up;
    trainer.step(batch, 1000);
  }
  std::printf("  training step, %s, %s, %d steps after one untimed (ms a step):\n", device.str().c_str(),
              set ? ("frames of " + dataroot).c_str() : "a made-up frame", steps);
  for (const auto& [part, seconds] : times.seconds) {
    std::printf("    %-36s %8.1f  %5.1f%%\n", part.c_str(), 1e3 * seconds / steps, 100.0 * seconds / times.total());
  }
  std::printf("    %-36s %8.1f\n", "step", 1e3 * times.total() / steps);
  if (!profile.empty()) {  // one more step, its operators traced
    trainer.setPartTimes(nullptr);
    made_up.frames = {static_cast<std::size_t>(steps) + 2};
    made_up.previous = {steps + 1};
    made_up.has_next = {true};
    const OccBatch batch = set ? trainer.prepare(*set, {set->size() - 1}) : made_up;
    const torch::autograd::profiler::RecordProfile guard(profile);
    trainer.step(batch, 1000);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"OccNet-family training step by part"};
  std::string config_file, dataroot, profile, device_name = "cpu";
  int steps = 6, threads = 0;
  app.add_option("config", config_file, "configs/perception/*.yaml")->required()->check(CLI::ExistingFile);
  app.add_option("--steps", steps, "timed steps (after one untimed)")->check(CLI::Range(1, 1000));
  app.add_option("--dataroot", dataroot, "time steps on this dataroot's training frames (the config's data.version and "
                                         "train_occupancy_index), data reading included")
      ->check(CLI::ExistingDirectory);
  app.add_option("--device", device_name, "cpu or cuda")->check(CLI::IsMember({"cpu", "cuda"}));
  app.add_option("--threads", threads, "torch threads (0: torch's default)")->check(CLI::Range(0, 1024));
  app.add_option("--profile", profile, "trace one more step's operators into this file (chrome://tracing)");
  CLI11_PARSE(app, argc, argv);
  const auto chosen = bench::benchDevice(device_name, threads);
  if (!chosen) return 2;
  const torch::Device device = *chosen;
  try {
    const auto config = loadOccExperimentConfig(config_file);
    std::printf("%s (%s)\n", config_file.c_str(), config.model.kind.c_str());
    timeTrainSteps(config, steps, device, dataroot, profile);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", config_file.c_str(), e.what());
    return 1;
  }
  return 0;
}
