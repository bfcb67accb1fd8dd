#pragma once
// What the OccNet benchmarks share: a camera rig that needs no dataset, and the device and
// threads of their --device / --threads options.

#include <torch/torch.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace occloop::bench {

// Six cameras 60 degrees apart at 1.5 m, 70 degrees wide (nuScenes-like), as img_from_frame.
inline torch::Tensor cameraRing(int64_t cams, int64_t h, int64_t w) {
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

// The torch device named `name` ("cpu" or "cuda") with `threads` intra-op threads (0: torch's
// default); nothing, with the reason printed, where this libtorch has no CUDA device.
inline std::optional<torch::Device> benchDevice(const std::string& name, int threads) {
  if (threads > 0) torch::set_num_threads(threads);
  if (name == "cuda" && !torch::cuda::is_available()) {
    std::fprintf(stderr, "--device cuda: this libtorch has no CUDA device\n");
    return std::nullopt;
  }
  return name == "cuda" ? torch::Device(torch::kCUDA, 0) : torch::Device(torch::kCPU);
}

}  // namespace occloop::bench
