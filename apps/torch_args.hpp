#pragma once
// The options of the commands that run a torch model (train-occ, infer): the device and torch's
// thread count.

#include <torch/torch.h>

#include <CLI/CLI.hpp>
#include <string>

namespace occloop::apps {

struct TorchArgs {
  std::string device = "cpu";  // cpu | cuda
  int threads = 0;             // 0: torch's default
};

void addTorchOptions(CLI::App* sub, TorchArgs& args);
// Sets the thread count and returns the device (GPU `gpu` modulo the GPUs there are, for cuda);
// throws std::runtime_error for cuda where this libtorch has no CUDA device.
torch::Device torchDevice(const TorchArgs& args, int gpu = 0);

}  // namespace occloop::apps
