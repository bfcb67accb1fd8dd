#pragma once
// The image backbone and neck of OccNet (reference.md section 3): a ResNet trunk and an FPN, in
// the libtorch module idiom.
//
// ResNet depths 18 and 34 (basic blocks) and 50 and 101 (bottlenecks, torchvision's layout: the
// stride on the 3 x 3 convolution) at any base width (64 is the published one; the tiny CPU
// configs use 16). The public OccNet / BEVFormer R101 config uses deformable convolutions in
// stages 3-4 (DCNv2); they are replaced by plain 3 x 3 convolutions here (libtorch has no DCN op),
// which keeps the parameter layout of torchvision's ResNet, so its ImageNet weights load.
// Normalization: "batch" (frozen-statistics fine-tuning as the reference does is a training
// choice) or "group" (32 groups: independent of the per-process batch, so data-parallel results do
// not depend on the number of processes).

#include <torch/torch.h>

#include <filesystem>
#include <string>
#include <vector>

namespace occloop {

struct BackboneOptions {
  int depth = 50;              // 18, 34, 50 or 101
  int64_t base_width = 64;     // channels of the stem; stage i has base_width * 2^i (x4 in bottlenecks)
  std::string norm = "group";  // "batch" | "group"
  std::vector<int> out_stages = {1, 2, 3};  // stages returned (0-3: strides 4, 8, 16, 32)
};

class ResNetImpl : public torch::nn::Module {
 public:
  explicit ResNetImpl(const BackboneOptions& options);
  // (N, 3, H, W) -> the feature maps of options.out_stages, in order.
  std::vector<torch::Tensor> forward(const torch::Tensor& images);
  // Channels of each returned map.
  std::vector<int64_t> outChannels() const;
  const BackboneOptions& options() const { return options_; }

 private:
  BackboneOptions options_;
  torch::nn::Sequential stem{nullptr};
  std::vector<torch::nn::Sequential> stages_;
  std::vector<int64_t> stage_channels_;
};
TORCH_MODULE(ResNet);

struct FpnOptions {
  std::vector<int64_t> in_channels = {512, 1024, 2048};
  int64_t out_channels = 256;
  int num_outs = 4;  // extra levels by stride-2 3 x 3 convolutions on the last output
};

class FpnImpl : public torch::nn::Module {
 public:
  explicit FpnImpl(const FpnOptions& options);
  std::vector<torch::Tensor> forward(const std::vector<torch::Tensor>& features);

 private:
  FpnOptions options_;
  std::vector<torch::nn::Conv2d> lateral_, output_, extra_;
};
TORCH_MODULE(Fpn);

// Loads torchvision ResNet weights (ImageNet) into `net` from a state dict a user saved with
//   python3 -c "import torch, torchvision; m = torchvision.models.resnet50(weights='IMAGENET1K_V2');
//               torch.save(dict(m.state_dict()), 'resnet50.pt')"
// (nothing is downloaded here: the file is the user's). Names are mapped from torchvision's
// (conv1, bn1, layerS.B.convK / bnK / downsample.N) to this module's; the classifier (fc.*) is
// skipped, and BatchNorm statistics are skipped by a GroupNorm net (whose affine weights load).
// Returns the number of tensors copied. Throws std::runtime_error naming the file and key for an
// unreadable file, a tensor of another shape, or a weight of `net` the file lacks.
int64_t loadTorchvisionResNet(ResNetImpl& net, const std::filesystem::path& state_dict);

// The number of trainable parameters of a module.
int64_t parameterCount(const torch::nn::Module& module);

}  // namespace occloop
