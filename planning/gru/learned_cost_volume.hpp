#pragma once
// ST-P3's learned cost volume (reference.md section 5: the `learned_volume` cost term, x100) as a
// small libtorch network on the BEV stack, with its max-margin training.
//
// Network: the BEV stack (obstacle layer per step, drivable, lane dividers) average-pooled by
// `downsample`, plus three planes (each cell centre's x and y in units of 50 m, the ego speed times
// speed_scale: a convolution cannot tell where the ego is, or how fast it goes, from the stack
// alone) -> Conv3x3-ReLU, dilated Conv3x3-ReLU, Conv3x3-ReLU, Conv1x1 -> softplus: one
// non-negative cost map per trajectory step at the pooled resolution.
//
// Training (ST-P3's Planning.loss, planning_model.py): per sample, over the candidates c the
// command allows,
//   L = max_c relu( sum_k relu(V_gt,k - V_c,k) + (F_gt - F_c) + mean_k |p_c,k - p_gt,k|^2 )
// where V_.,k = clamp(factor * clamp(C_k(cell), 0, 1000), 0, clamp) is the learned_volume term at
// pose k and F the planner's total of its other (fixed) terms, weighted and normalized; the batch
// loss is 0.5 x the mean (ST-P3's weight of it beside the GRU's SmoothL1). `loss: stp3` is that;
// ST-P3 puts its fixed per-pose terms inside the per-step relu with the volume, here they enter as
// the trajectory total the planner computes (they carry no gradient; it changes which candidate
// is the maximum, not the volume's gradient at it). `loss: hinge` drops the inner relu
// (sum_k (V_gt,k - V_c,k)), so raising a candidate's cost above the expert's keeps paying.
//
// Only this library includes torch; planners see the model through the cost volume registry once
// registerLearnedCostVolume() has run (name "learned").

#include <torch/torch.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/config/horizon.hpp"
#include "core/config/domain.hpp"
#include "core/config/training_limits.hpp"
#include "planning/core/planning_input.hpp"
#include "planning/core/trajectory.hpp"
#include "planning/gru/registration.hpp"
#include "planning/costs/cost_volume.hpp"
#include "planning/planners/planner.hpp"

namespace occloop {

struct LearnedCostVolumeParams {
  int in_channels = 9;  // the BEV stack: steps + 2
  int channels = 16;
  int downsample = 4;
  int steps = Horizon::kStp3Steps;
  double speed_scale = 0.1;  // the speed plane: ego speed (m/s) x this
  template <class A>
  void visit(A& a) {
    a("in_channels", in_channels, Domain::closed(1, 1024));
    a("channels", channels, Domain::closed(1, 1024));
    a("downsample", downsample, Domain::closed(1, 64));
    a("steps", steps, Domain::closed(1, 100));
    a("speed_scale", speed_scale, Domain::nonNegative());
  }
};

class LearnedCostVolumeNetImpl : public torch::nn::Module {
 public:
  explicit LearnedCostVolumeNetImpl(const LearnedCostVolumeParams& p);
  // input (B, in_channels + 3, h, w) -> cost maps (B, steps, h, w), >= 0.
  torch::Tensor forward(const torch::Tensor& input);
  const LearnedCostVolumeParams& params() const { return params_; }

 private:
  LearnedCostVolumeParams params_;
  torch::nn::Sequential body_{nullptr};
};
TORCH_MODULE(LearnedCostVolumeNet);

// The network input of one planning input (C + 3, h, w).
torch::Tensor costVolumeInput(const PlanningInput& input, const LearnedCostVolumeParams& p);
// The network's maps as the planner's CostVolume.
CostVolume toCostVolume(const torch::Tensor& maps, const BevGridSpec& grid, int downsample);

// How the volume term enters a planner (the `learned_volume` term's parameters, ST-P3's values).
struct VolumeTermParams {
  double factor = 100.0, volume_clamp = 1000.0, clamp = 100.0;
};

// What the loss needs of one planning input: the network input, the allowed candidates (with the
// planner's fixed total, their map cells per pose and their margin to the expert) and the expert.
struct CostVolumeExample {
  torch::Tensor input;         // (C + 3, h, w)
  torch::Tensor fixed;         // (N) float: the planner's total of its terms, scored with the expert (the loss)
  torch::Tensor fixed_plan;    // (N) float: the same as plan() scores it, without the expert (the argmin)
  torch::Tensor cells;         // (N, T) int64: flat map cell of each pose
  torch::Tensor margin;        // (N) float: mean over poses of the squared distance to the expert (m^2)
  torch::Tensor expert_cells;  // (T) int64
  float expert_fixed = 0;
  CandidateSet candidates;     // the allowed candidates, in the order above
};
// `plan` is `planner`'s plan of `input` (without a cost volume). The loss compares totals of one
// scoring of the candidates and the expert together (normalized together, as cost-weight learning
// does); the argmin uses the plan's own totals, as plan() will.
CostVolumeExample makeCostVolumeExample(const SamplingPlanner& planner, const PlanningInput& input, const Plan& plan,
                                        const Trajectory& expert, const LearnedCostVolumeParams& params);

struct CostVolumeTrainerParams {
  std::string loss = "stp3";  // stp3 | hinge (see above)
  double learning_rate = 1e-3;
  double weight_decay = 0.01;
  double grad_clip = 35.0;
  int batch_size = 16;
  std::uint64_t seed = 0;
  template <class A>
  void visit(A& a) {
    a.oneOf("loss", loss, {"stp3", "hinge"});
    a("learning_rate", learning_rate, Domain::openClosed(0, kMaxOptimizerSetting));
    a("weight_decay", weight_decay, Domain::closed(0, kMaxOptimizerSetting));
    a("grad_clip", grad_clip, Domain::openClosed(0, kMaxOptimizerSetting));
    a("batch_size", batch_size, Domain::closed(1, 4096));
    a("seed", seed);
  }
};

class CostVolumeTrainer {
 public:
  CostVolumeTrainer(const LearnedCostVolumeParams& model, const CostVolumeTrainerParams& training,
                    const VolumeTermParams& term = {});
  // One pass in seeded-shuffled batches; returns the mean loss.
  double epoch(const std::vector<CostVolumeExample>& examples);
  // Mean loss without updating.
  double evaluate(const std::vector<CostVolumeExample>& examples);
  // The argmin of fixed + volume term over each example's candidates, with the current weights.
  std::vector<Trajectory> select(const std::vector<CostVolumeExample>& examples);
  void save(const std::filesystem::path& checkpoint) const;
  void restore(const std::filesystem::path& checkpoint);
  LearnedCostVolumeNet& net() { return net_; }

 private:
  torch::Tensor batchLoss(const std::vector<const CostVolumeExample*>& batch);
  torch::Tensor volumeTerm(const torch::Tensor& maps, const torch::Tensor& cells) const;

  LearnedCostVolumeNet net_;
  CostVolumeTrainerParams training_;
  VolumeTermParams term_;
  std::unique_ptr<torch::optim::AdamW> optimizer_;
  std::uint64_t epochs_done_ = 0;
};

// Saves / loads a checkpoint: the weights plus "<checkpoint>.yaml" with the model parameters.
void saveCostVolumeCheckpoint(LearnedCostVolumeNet& net, const std::filesystem::path& checkpoint);
LearnedCostVolumeNet loadCostVolumeCheckpoint(const std::filesystem::path& checkpoint);

}  // namespace occloop
