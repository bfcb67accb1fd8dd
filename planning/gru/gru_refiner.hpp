#pragma once
// The ST-P3 GRU refiner (reference.md section 5) in libtorch, with its trainer.
//
// Encoder: the input's feature map (front-camera or BEV feature, C x H x W), or, where no learned
// feature exists, the rasterized BEV stack (obstacle layers, drivable, lane dividers), through a
// conv stack to the 256-d initial hidden state. GRUCell(6, 256) runs for the trajectory's steps with
// input [previous output (x, y), selected waypoint (x, y), target (x, y)]; the decoder
// Linear(256, 256)-ReLU-Linear(256, 2) gives each waypoint as an offset from the selected one
// (so an untrained refiner starts close to the argmin). Coordinates are scaled by 1/10 m inside.
//
// Only this library includes torch; the planner sees it through the Refiner registry once
// registerGruRefiner() has run.

#include <torch/torch.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/config/horizon.hpp"
#include "core/config/domain.hpp"
#include "core/config/training_limits.hpp"
#include "planning/core/planning_input.hpp"
#include "planning/core/trajectory.hpp"
#include "planning/gru/registration.hpp"
#include "planning/refine/refiner.hpp"

namespace occloop {

struct GruRefinerParams {
  int hidden = 256;
  int in_channels = 9;      // feature channels; the BEV stack has steps + 2 = 9
  int bev_downsample = 4;   // average-pooling of the BEV stack before the conv stack
  int steps = Horizon::kStp3Steps;
  template <class A>
  void visit(A& a) {
    a("hidden", hidden, Domain::closed(1, 8192));
    a("in_channels", in_channels, Domain::closed(1, 1024));
    a("bev_downsample", bev_downsample, Domain::closed(1, 64));
    a("steps", steps, Domain::closed(1, 100));
  }
};

class GruRefinerNetImpl : public torch::nn::Module {
 public:
  explicit GruRefinerNetImpl(const GruRefinerParams& p);
  // feature (B, C, H, W); selected (B, T, 2) and target (B, 2) in metres -> waypoints (B, T, 2) in metres.
  torch::Tensor forward(const torch::Tensor& feature, const torch::Tensor& selected, const torch::Tensor& target);
  const GruRefinerParams& params() const { return params_; }

 private:
  GruRefinerParams params_;
  torch::nn::Sequential encoder_{nullptr};
  torch::nn::Linear to_hidden_{nullptr};
  torch::nn::GRUCell gru_{nullptr};
  torch::nn::Sequential decoder_{nullptr};
};
TORCH_MODULE(GruRefinerNet);

// The network input of one planning input: its feature map, or its BEV stack (C, H, W).
torch::Tensor featureTensor(const PlanningInput& input, const GruRefinerParams& params);

struct GruSample {
  torch::Tensor feature;     // (C, H, W)
  Trajectory selected;       // the planner's argmin
  Trajectory expert;         // the logged trajectory
  Eigen::Vector2d target = Eigen::Vector2d::Zero();
};
GruSample makeGruSample(const PlanningInput& input, const Trajectory& selected, const Trajectory& expert,
                        const GruRefinerParams& params);

struct GruTrainerParams {
  double learning_rate = 2e-4;
  double weight_decay = 0.01;
  double grad_clip = 35.0;
  int batch_size = 16;
  std::uint64_t seed = 0;
  template <class A>
  void visit(A& a) {
    a("learning_rate", learning_rate, Domain::openClosed(0, kMaxOptimizerSetting));
    a("weight_decay", weight_decay, Domain::closed(0, kMaxOptimizerSetting));
    a("grad_clip", grad_clip, Domain::openClosed(0, kMaxOptimizerSetting));
    a("batch_size", batch_size, Domain::closed(1, 4096));
    a("seed", seed);
  }
};

// Trains the refiner with SmoothL1 to the expert waypoints (AdamW, gradient clipping).
class GruTrainer {
 public:
  GruTrainer(const GruRefinerParams& model, const GruTrainerParams& training);
  // One optimisation step on a batch; returns its loss.
  double step(const std::vector<const GruSample*>& batch);
  // One pass over the samples in seeded-shuffled batches; returns the mean loss.
  double epoch(const std::vector<GruSample>& samples);
  // Mean loss without updating (validation).
  double evaluate(const std::vector<GruSample>& samples);
  // The refined waypoints (metres, the samples' frame) of every sample, without updating.
  std::vector<std::vector<Eigen::Vector2d>> predict(const std::vector<GruSample>& samples);
  GruRefinerNet& net() { return net_; }
  void save(const std::filesystem::path& checkpoint) const;
  // Loads saved weights into the net (in place: the optimiser keeps training them). Throws
  // std::runtime_error naming the file when it cannot be read.
  void restore(const std::filesystem::path& checkpoint);

 private:
  GruRefinerNet net_;
  GruTrainerParams training_;
  std::unique_ptr<torch::optim::AdamW> optimizer_;
  std::uint64_t epochs_done_ = 0;
};

// Saves / loads a checkpoint: the weights plus "<checkpoint>.yaml" with the model parameters.
void saveGruCheckpoint(GruRefinerNet& net, const std::filesystem::path& checkpoint);
GruRefinerNet loadGruCheckpoint(const std::filesystem::path& checkpoint);

}  // namespace occloop
