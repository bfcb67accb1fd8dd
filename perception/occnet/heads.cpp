#include "perception/occnet/heads.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace occloop {
namespace nn = torch::nn;

VoxelMlpImpl::VoxelMlpImpl(const VoxelMlpOptions& o) {
  mlp = register_module(
      "mlp", nn::Sequential(nn::Linear(o.in_channels, o.hidden), nn::Linear(o.hidden, o.hidden),
                            nn::LayerNorm(nn::LayerNormOptions({o.hidden})), nn::ReLU(true),
                            nn::Linear(o.hidden, o.hidden), nn::LayerNorm(nn::LayerNormOptions({o.hidden})),
                            nn::ReLU(true), nn::Linear(o.hidden, o.out_channels)));
}

torch::Tensor VoxelMlpImpl::forward(const torch::Tensor& voxels) {
  // Channels last for the Linear layers, then back.
  const auto x = voxels.movedim(1, -1);
  return mlp->forward(x).movedim(-1, 1);
}

torch::Tensor VoxelMlpImpl::hidden(const torch::Tensor& voxels) {
  auto x = voxels.movedim(1, -1);
  for (auto layer = mlp->begin(); layer + 1 != mlp->end(); ++layer) x = layer->forward(x);
  return x.movedim(-1, 1);
}

torch::Tensor VoxelMlpImpl::output(const torch::Tensor& hidden) {
  return (mlp->end() - 1)->forward(hidden.movedim(1, -1)).movedim(-1, 1);
}

void VoxelMlpImpl::setOutputBias(double value) {
  torch::NoGradGuard no_grad;
  mlp->ptr<nn::LinearImpl>(mlp->size() - 1)->bias.fill_(value);
}

VoxelUpsampleImpl::VoxelUpsampleImpl(int64_t channels, const std::array<int64_t, 3>& factors)
    : channels_(channels), factors_(factors) {
  const int64_t blocks = factors[0] * factors[1] * factors[2];
  linear_ = register_module("linear", nn::Linear(channels, blocks * channels));
  torch::NoGradGuard no_grad;
  linear_->weight.copy_(torch::eye(channels).repeat({blocks, 1}));
  linear_->bias.zero_();
}

torch::Tensor VoxelUpsampleImpl::forward(const torch::Tensor& voxels) {
  const int64_t n = voxels.size(0), z = voxels.size(2), h = voxels.size(3), w = voxels.size(4);
  const auto [fz, fy, fx] = factors_;
  const auto blocks = linear_->forward(voxels.movedim(1, -1));  // (N, Z, H, W, fz fy fx C)
  return blocks.view({n, z, h, w, fz, fy, fx, channels_})
      .permute({0, 7, 1, 4, 2, 5, 3, 6})  // (N, C, Z, fz, H, fy, W, fx)
      .reshape({n, channels_, z * fz, h * fy, w * fx});
}

torch::Tensor sigmoidFocalLoss(const torch::Tensor& logits, const torch::Tensor& labels,
                               const FocalLossOptions& o, double avg_factor) {
  const int64_t k = logits.size(1);
  if (labels.dim() != logits.dim() - 1)
    throw std::invalid_argument("focal loss: labels must be (N, ...) for logits (N, K, ...)");
  // One-hot targets with an extra column for free, dropped: free voxels are negatives everywhere.
  const auto target =
      torch::one_hot(labels.clamp(0, k), k + 1).narrow(-1, 0, k).movedim(-1, 1).to(logits.dtype());
  const auto p = torch::sigmoid(logits);
  const auto ce = nn::functional::binary_cross_entropy_with_logits(
      logits, target, nn::functional::BinaryCrossEntropyWithLogitsFuncOptions().reduction(torch::kNone));
  const auto p_t = p * target + (1 - p) * (1 - target);
  const auto alpha_t = o.alpha * target + (1 - o.alpha) * (1 - target);
  auto loss = alpha_t * ce * (1 - p_t).pow(o.gamma);
  if (o.label_weights.defined()) {
    if (o.label_weights.numel() != k + 1) {
      throw std::invalid_argument("focal loss: " + std::to_string(o.label_weights.numel()) + " label weights for " +
                                  std::to_string(k) + " classes and free");
    }
    const auto w = o.label_weights.to(logits.options()).index_select(0, labels.clamp(0, k).flatten()).view_as(labels);
    loss = loss * w.unsqueeze(1);
  }
  const double n = avg_factor > 0 ? avg_factor : std::max<double>(1.0, (labels < k).sum().item<double>());
  return loss.sum() / n;
}

torch::Tensor foregroundFlowL1(const torch::Tensor& flow, const torch::Tensor& target_flow,
                               const torch::Tensor& foreground, double avg_factor) {
  const auto mask = foreground.unsqueeze(1).to(flow.dtype());
  const double n = avg_factor > 0 ? avg_factor : std::max<double>(1.0, foreground.sum().item<double>());
  return ((flow - target_flow).abs() * mask).sum() / n;
}

}  // namespace occloop
