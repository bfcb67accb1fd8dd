// The OccNet family's size and speed at the configs' sizes: parameter counts by part beside the
// paper's, (with --forward N) the time and peak memory of N inference passes of one frame with the
// temporal state of the previous one, on random images seen by a ring of six cameras, and (with
// --train-steps N) the milliseconds of a training step by part (data, history frames, the model's
// parts forward, losses, backward, optimizer), on a made-up frame or on a dataroot's frames.
//
//   occloop_bench_occnet configs/perception/occnet_r50.yaml [more.yaml ...]        counts only
//   occloop_bench_occnet --forward 3 [--device cuda] [--threads 2] configs/perception/occnet_r50.yaml
//   occloop_bench_occnet --train-steps 5 [--dataroot DIR] --threads 2 configs/perception/occnet_tiny.yaml
// Peak memory is the process's peak resident set, and on a GPU torch's peak allocation over the
// timed passes (a CUDA libtorch build): run one config per process for clean figures.
// bench/standalone/CMakeLists.txt builds this file alone, with libtorch and four small libraries.

#include <sys/resource.h>
#include <torch/csrc/autograd/profiler_legacy.h>
#include <torch/torch.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#ifdef OCCLOOP_TORCH_CUDA
#include <c10/cuda/CUDACachingAllocator.h>
#endif

#include "core/classes/class_tables.hpp"
#include "perception/occnet/occ_trainer.hpp"
#include "perception/occnet/occnet_config.hpp"
#include "perception/occnet/occnet_model.hpp"

namespace {
using namespace occloop;

// Six cameras 60 degrees apart at 1.5 m, 70 degrees wide (nuScenes-like), as img_from_frame.
torch::Tensor cameraRing(int64_t cams, int64_t h, int64_t w) {
  std::vector<torch::Tensor> out;
  const double f = w / (2.0 * std::tan(35.0 * M_PI / 180.0));
  for (int64_t i = 0; i < cams; ++i) {
    const double yaw = 2.0 * M_PI * static_cast<double>(i) / static_cast<double>(cams);
    const double c = std::cos(yaw), s = std::sin(yaw);
    auto cam = torch::zeros({4, 4}, torch::kFloat64);
    cam[0][0] = s, cam[0][1] = -c;  // image right
    cam[1][2] = -1, cam[1][3] = 1.5;  // image down, the camera 1.5 m up
    cam[2][0] = c, cam[2][1] = s;   // depth
    cam[3][3] = 1;
    auto k = torch::eye(4, torch::kFloat64);
    k[0][0] = k[1][1] = f;
    k[0][2] = w / 2.0;
    k[1][2] = h / 2.0;
    out.push_back(torch::matmul(k, cam).to(torch::kFloat32));
  }
  return torch::stack(out).unsqueeze(0);
}

double millions(int64_t n) { return static_cast<double>(n) / 1e6; }

#ifdef OCCLOOP_TORCH_CUDA
namespace cuda_alloc = c10::cuda::CUDACachingAllocator;
void resetGpuPeak(const torch::Device& device) {
  if (device.is_cuda()) cuda_alloc::resetPeakStats(device.index());
}
// torch's peak allocated bytes on the device since the last reset, in GB; NaN on the CPU. Entry 0
// of allocated_bytes is StatType::AGGREGATE (all pools), whose namespace moved in libtorch 2.5.
double gpuPeakGb(const torch::Device& device) {
  if (!device.is_cuda()) return std::nan("");
  const auto stats = cuda_alloc::getDeviceStats(device.index());
  return static_cast<double>(stats.allocated_bytes[0].peak) / 1e9;
}
#else
void resetGpuPeak(const torch::Device&) {}
double gpuPeakGb(const torch::Device&) { return std::nan(""); }
#endif

void printCounts(const std::string& path, const OccExperimentConfig& config, OccNet& model) {
  const auto n = countParameters(model);
  std::printf("%s (%s, ResNet-%d)\n", path.c_str(), config.model.kind.c_str(), config.model.backbone.depth);
  std::printf("  parameters (M): backbone %.2f, FPN + embeddings %.2f, queries %.2f, encoder %.2f, "
              "decoder/lift %.2f, heads %.2f, total %.2f",
              millions(n.backbone), millions(n.neck), millions(n.queries), millions(n.encoder),
              millions(n.decoder), millions(n.heads), millions(n.total));
  if (config.published.parameters_m) std::printf(" (paper %.0f)", *config.published.parameters_m);
  std::printf("\n");
}

void timeForward(const OccExperimentConfig& config, OccNet& model, int passes, const torch::Device& device,
                 const std::string& profile) {
  torch::NoGradGuard no_grad;
  model->eval();
  const auto& c = config.model;
  const int64_t h = config.model.input.image_size[0], w = config.model.input.image_size[1];
  OccNetInput in;
  in.images = torch::randn({1, c.cameras(), 3, h, w}, device);
  in.img_from_frame = cameraRing(c.cameras(), h, w).to(device);
  in.world_from_frame = torch::eye(4, device).unsqueeze(0);
  OccNetState state = model->forward(in).state;  // the first frame, untimed: builds the state
  if (device.is_cuda()) torch::cuda::synchronize();
  resetGpuPeak(device);
  double total = 0.0;
  for (int i = 0; i < passes; ++i) {
    const auto start = std::chrono::steady_clock::now();
    auto out = model->forward(in, state);
    if (device.is_cuda()) torch::cuda::synchronize();
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    state = std::move(out.state);
  }
  const double gpu_gb = gpuPeakGb(device);  // the timed passes' peak
  if (!profile.empty()) {  // one more pass, its operators traced
    const torch::autograd::profiler::RecordProfile guard(profile);
    model->forward(in, state);
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  std::printf("  forward, %lld x %lld images, %s: %.3f s a frame (%.2f frames/s) over %d passes, peak RSS %.2f GB",
              static_cast<long long>(h), static_cast<long long>(w), device.str().c_str(), total / passes,
              passes / total, passes, static_cast<double>(usage.ru_maxrss) / (1024.0 * 1024.0));
  if (!std::isnan(gpu_gb)) std::printf(", peak GPU allocation %.2f GB", gpu_gb);
  std::printf("\n");
}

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

// --train-steps: one untimed step, then `steps` timed ones; milliseconds a step by part.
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
    const OccBatch batch = set ? trainer.prepare(*set, {set->size() - 1}) : made_up;
    const torch::autograd::profiler::RecordProfile guard(profile);
    trainer.step(batch, 1000);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"OccNet-family parameter counts and forward time"};
  std::vector<std::string> configs;
  int passes = 0, threads = 0;
  std::string device_name = "cpu";
  app.add_option("configs", configs, "configs/perception/*.yaml")->required()->check(CLI::ExistingFile);
  app.add_option("--forward", passes, "inference passes to time (0: counts only)")->check(CLI::Range(0, 1000));
  app.add_option("--device", device_name, "cpu or cuda")->check(CLI::IsMember({"cpu", "cuda"}));
  app.add_option("--threads", threads, "torch threads (0: torch's default)")->check(CLI::Range(0, 1024));
  int train_steps = 0;
  std::string dataroot;
  app.add_option("--train-steps", train_steps, "training steps to time by part (0: none)")->check(CLI::Range(0, 1000));
  app.add_option("--dataroot", dataroot, "with --train-steps: time steps on this dataroot's training frames (the "
                                         "config's data.version and train_occupancy_index), data reading included")
      ->check(CLI::ExistingDirectory);
  std::string profile;
  app.add_option("--profile", profile, "after the timed passes (or steps), trace one more pass's (step's) operators into this file (chrome://tracing)");
  CLI11_PARSE(app, argc, argv);
  if (threads > 0) torch::set_num_threads(threads);
  if (device_name == "cuda" && !torch::cuda::is_available()) {
    std::fprintf(stderr, "--device cuda: this libtorch has no CUDA device\n");
    return 2;
  }
  const torch::Device device = device_name == "cuda" ? torch::Device(torch::kCUDA, 0) : torch::Device(torch::kCPU);
  for (const auto& path : configs) {
    try {
      const auto config = loadOccExperimentConfig(path);
      torch::manual_seed(0);
      OccNet model(config.model);
      model->to(device);
      printCounts(path, config, model);
      if (passes > 0) timeForward(config, model, passes, device, profile);
      if (train_steps > 0) timeTrainSteps(config, train_steps, device, dataroot, profile);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", path.c_str(), e.what());
      return 1;
    }
  }
  return 0;
}
