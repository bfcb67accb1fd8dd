// The OccNet family's size and speed at the configs' sizes: parameter counts by part beside the
// paper's, and (with --forward N) the time and peak memory of N inference passes of one frame
// with the temporal state of the previous one, on random images seen by a ring of six cameras
// (the training step by part: occnet_train_bench.cpp).
//
//   occloop_bench_occnet configs/perception/occnet_r50.yaml [more.yaml ...]        counts only
//   occloop_bench_occnet --forward 3 [--device cuda] [--threads 2] configs/perception/occnet_r50.yaml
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
#include <string>
#include <vector>

#ifdef OCCLOOP_TORCH_CUDA
#include <c10/cuda/CUDACachingAllocator.h>
#endif

#include "bench/occnet_bench_support.hpp"
#include "perception/occnet/occnet_config.hpp"
#include "perception/occnet/occnet_model.hpp"

namespace {
using namespace occloop;
using bench::cameraRing;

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
  std::string profile;
  app.add_option("--profile", profile, "after the timed passes, trace one more pass's operators into this file (chrome://tracing)");
  CLI11_PARSE(app, argc, argv);
  const auto chosen = bench::benchDevice(device_name, threads);
  if (!chosen) return 2;
  const torch::Device device = *chosen;
  for (const auto& path : configs) {
    try {
      const auto config = loadOccExperimentConfig(path);
      torch::manual_seed(0);
      OccNet model(config.model);
      model->to(device);
      printCounts(path, config, model);
      if (passes > 0) timeForward(config, model, passes, device, profile);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", path.c_str(), e.what());
      return 1;
    }
  }
  return 0;
}
