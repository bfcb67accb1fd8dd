#pragma once
// OccNet's heads on the voxel descriptor (reference.md section 3) and their losses.
//
// The occupancy head is an MLP per voxel: Linear(C -> 128), two x (Linear + LayerNorm + ReLU),
// Linear(-> classes), the classes without free (free has no channel; at inference a constant
// score is appended before the argmax, volume_tensor.hpp). The flow head has the same shape with
// 2 outputs (vx, vy). Losses: sigmoid focal loss (gamma 2, alpha 0.25) over every voxel, free ones
// as all-negative targets, divided by the number of non-free voxels; L1 on the flow of
// foreground voxels, divided by their number. The divisors are arguments so data-parallel
// training can pass counts all-reduced over the processes.

#include <torch/torch.h>

#include <array>

namespace occloop {

struct VoxelMlpOptions {
  int64_t in_channels = 64;
  int64_t hidden = 128;
  int64_t out_channels = 16;
};

class VoxelMlpImpl : public torch::nn::Module {
 public:
  explicit VoxelMlpImpl(const VoxelMlpOptions& options);
  // (N, C, Z, H, W) -> (N, out, Z, H, W): output(hidden(voxels)).
  torch::Tensor forward(const torch::Tensor& voxels);
  // Every layer but the last: (N, C, Z, H, W) -> (N, hidden, Z, H, W); and the last.
  torch::Tensor hidden(const torch::Tensor& voxels);
  torch::Tensor output(const torch::Tensor& hidden);
  // Sets the last layer's bias to `value` (the reference starts the occupancy logits at the
  // class prior, log(p / (1 - p))).
  void setOutputBias(double value);

 private:
  torch::nn::Sequential mlp{nullptr};
};
TORCH_MODULE(VoxelMlp);

// heads.upsample (occnet_config.hpp): (N, C, Z, H, W) -> (N, C, fz Z, fy H, fx W). Per voxel,
// Linear(C -> fz fy fx C) channels last; output channel block (a, b, c) (row-major over the
// factors) becomes sub-voxel (fz z + a, fy y + b, fx x + c), a voxel shuffle. It starts as the
// nearest-neighbour copy (each block the identity, bias 0), so a model fine-tuned from one
// without it starts from the same occupancy.
class VoxelUpsampleImpl : public torch::nn::Module {
 public:
  VoxelUpsampleImpl(int64_t channels, const std::array<int64_t, 3>& factors);
  torch::Tensor forward(const torch::Tensor& voxels);

 private:
  int64_t channels_;
  std::array<int64_t, 3> factors_;
  torch::nn::Linear linear_{nullptr};
};
TORCH_MODULE(VoxelUpsample);

struct FocalLossOptions {
  double gamma = 2.0;
  double alpha = 0.25;
  // Optional (K + 1) weights by label, free last: each voxel's loss (over every channel) is
  // multiplied by its label's weight (class balance, occ_trainer.hpp). Undefined: all 1.
  torch::Tensor label_weights;
};

// logits (N, K, ...) against labels (N, ...) with values 0..K (K = free: no positive channel).
// Returns the summed focal loss divided by `avg_factor` (the number of non-free voxels when
// given as 0: counted here).
torch::Tensor sigmoidFocalLoss(const torch::Tensor& logits, const torch::Tensor& labels,
                               const FocalLossOptions& o, double avg_factor = 0.0);

// flow (N, 2, ...) against target_flow (N, 2, ...) on the voxels where `foreground` (N, ...) is
// true: the summed absolute error divided by `avg_factor` (their number when 0).
torch::Tensor foregroundFlowL1(const torch::Tensor& flow, const torch::Tensor& target_flow,
                               const torch::Tensor& foreground, double avg_factor = 0.0);

}  // namespace occloop
