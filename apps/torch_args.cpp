#include "apps/torch_args.hpp"

#include <stdexcept>

#include "apps/cli_checks.hpp"

namespace occloop::apps {

void addTorchOptions(CLI::App* sub, TorchArgs& args) {
  sub->add_option("--device", args.device, "cpu or cuda")->capture_default_str()->check(CLI::IsMember({"cpu", "cuda"}));
  sub->add_option("--threads", args.threads, "torch threads (0: torch's default)")->check(inDomain(Domain::closed(0, 1024)));
}

torch::Device torchDevice(const TorchArgs& args, int gpu) {
  if (args.threads > 0) torch::set_num_threads(args.threads);
  if (args.device != "cuda") return torch::Device(torch::kCPU);
  if (!torch::cuda::is_available()) throw std::runtime_error("--device cuda: this libtorch has no CUDA device");
  return torch::Device(torch::kCUDA, static_cast<c10::DeviceIndex>(gpu % static_cast<int>(torch::cuda::device_count())));
}

}  // namespace occloop::apps
