#include "planning/gru/gru_refiner.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/config/yaml_config.hpp"
#include "planning/gru/torch_checkpoint.hpp"
#include "planning/gru/batches.hpp"

namespace occloop {
namespace {
constexpr double kScale = 0.1;  // metres -> network units

torch::Tensor waypoints(const Trajectory& t, int steps) {
  if (static_cast<int>(t.size()) != steps) {
    throw std::invalid_argument("GRU refiner: trajectory has " + std::to_string(t.size()) + " poses, the model " +
                                std::to_string(steps));
  }
  torch::Tensor w = torch::empty({steps, 2});
  auto a = w.accessor<float, 2>();
  for (int k = 0; k < steps; ++k) {
    a[k][0] = static_cast<float>(t.points[k].x);
    a[k][1] = static_cast<float>(t.points[k].y);
  }
  return w;
}

Trajectory toTrajectory(const torch::Tensor& w, const Trajectory& like) {
  Trajectory out = like;
  auto a = w.accessor<float, 2>();
  double px = 0, py = 0, yaw = 0;
  const double dt = like.points.empty() ? 0.5 : like.points[0].t;
  for (std::size_t k = 0; k < out.size(); ++k) {
    const double x = a[k][0], y = a[k][1];
    const double seg = std::hypot(x - px, y - py);
    if (seg > 1e-3) yaw = std::atan2(y - py, x - px);
    out.points[k].x = x;
    out.points[k].y = y;
    out.points[k].yaw = yaw;
    out.points[k].v = seg / dt;
    px = x;
    py = y;
  }
  return out;
}
}  // namespace

GruRefinerNetImpl::GruRefinerNetImpl(const GruRefinerParams& p) : params_(p) {
  namespace nn = torch::nn;
  encoder_ = register_module(
      "encoder", nn::Sequential(nn::Conv2d(nn::Conv2dOptions(p.in_channels, 32, 3).stride(2).padding(1)), nn::ReLU(),
                                nn::Conv2d(nn::Conv2dOptions(32, 64, 3).stride(2).padding(1)), nn::ReLU(),
                                nn::Conv2d(nn::Conv2dOptions(64, 128, 3).stride(2).padding(1)), nn::ReLU(),
                                nn::AdaptiveAvgPool2d(nn::AdaptiveAvgPool2dOptions(1))));
  to_hidden_ = register_module("to_hidden", nn::Linear(128, p.hidden));
  gru_ = register_module("gru", nn::GRUCell(nn::GRUCellOptions(6, p.hidden)));
  decoder_ = register_module("decoder", nn::Sequential(nn::Linear(p.hidden, 256), nn::ReLU(), nn::Linear(256, 2)));
}

torch::Tensor GruRefinerNetImpl::forward(const torch::Tensor& feature, const torch::Tensor& selected,
                                         const torch::Tensor& target) {
  const auto batch = feature.size(0);
  torch::Tensor h = torch::tanh(to_hidden_->forward(encoder_->forward(feature).view({batch, 128})));
  const torch::Tensor sel = selected * kScale, tgt = target * kScale;
  torch::Tensor prev = torch::zeros({batch, 2}, feature.options());
  std::vector<torch::Tensor> outs;
  for (int t = 0; t < selected.size(1); ++t) {
    const torch::Tensor s = sel.select(1, t);
    h = gru_->forward(torch::cat({prev, s, tgt}, 1), h);
    prev = s + decoder_->forward(h);
    outs.push_back(prev);
  }
  return torch::stack(outs, 1) / kScale;
}

torch::Tensor featureTensor(const PlanningInput& input, const GruRefinerParams& p) {
  if (input.feature) {
    const FeatureMap& f = *input.feature;
    if (f.shape.size() != 3 || f.shape[0] != p.in_channels) {
      throw std::invalid_argument("GRU refiner: feature '" + f.kind + "' must be (C, H, W) with C = " +
                                  std::to_string(p.in_channels));
    }
    return torch::from_blob(const_cast<float*>(f.data.data()), f.shape, torch::kFloat32).clone();
  }
  const BevLayers& b = input.bev;
  const int channels = b.steps + 2;
  if (channels != p.in_channels) {
    throw std::invalid_argument("GRU refiner: the BEV stack has " + std::to_string(channels) +
                                " channels, the model expects " + std::to_string(p.in_channels));
  }
  torch::Tensor stack = torch::empty({channels, b.grid.ny, b.grid.nx});
  const auto cells = static_cast<std::size_t>(b.cells());
  float* dst = stack.data_ptr<float>();
  std::copy(b.obstacle.begin(), b.obstacle.end(), dst);
  std::copy(b.drivable.begin(), b.drivable.end(), dst + b.steps * cells);
  std::copy(b.lane_divider.begin(), b.lane_divider.end(), dst + (b.steps + 1) * cells);
  if (p.bev_downsample > 1) stack = torch::avg_pool2d(stack.unsqueeze(0), p.bev_downsample).squeeze(0);
  return stack;
}

GruSample makeGruSample(const PlanningInput& input, const Trajectory& selected, const Trajectory& expert,
                        const GruRefinerParams& params) {
  GruSample s;
  s.feature = featureTensor(input, params);
  s.selected = selected;
  s.expert = expert;
  if (input.target) s.target = *input.target;
  return s;
}

namespace {
struct Batch {
  torch::Tensor feature, selected, target, expert;
};
Batch collate(const std::vector<const GruSample*>& samples, int steps) {
  std::vector<torch::Tensor> f, s, t, e;
  for (const GruSample* g : samples) {
    f.push_back(g->feature);
    s.push_back(waypoints(g->selected, steps));
    e.push_back(waypoints(g->expert, steps));
    t.push_back(torch::tensor({static_cast<float>(g->target.x()), static_cast<float>(g->target.y())}));
  }
  return {torch::stack(f), torch::stack(s), torch::stack(t), torch::stack(e)};
}
}  // namespace

GruTrainer::GruTrainer(const GruRefinerParams& model, const GruTrainerParams& training)
    : net_(nullptr), training_(training) {
  torch::manual_seed(training.seed);  // weight initialisation draws from torch's generator
  net_ = GruRefinerNet(model);
  optimizer_ = std::make_unique<torch::optim::AdamW>(
      net_->parameters(), torch::optim::AdamWOptions(training.learning_rate).weight_decay(training.weight_decay));
}

double GruTrainer::step(const std::vector<const GruSample*>& batch) {
  net_->train();
  const Batch b = collate(batch, net_->params().steps);
  optimizer_->zero_grad();
  const torch::Tensor out = net_->forward(b.feature, b.selected, b.target);
  torch::Tensor loss = torch::smooth_l1_loss(out, b.expert);
  loss.backward();
  torch::nn::utils::clip_grad_norm_(net_->parameters(), training_.grad_clip);
  optimizer_->step();
  return loss.item<double>();
}

double GruTrainer::epoch(const std::vector<GruSample>& samples) {
  double total = 0;
  std::size_t n = 0;
  for (const auto& batch : shuffledBatchesOf(samples, training_.batch_size, training_.seed, ++epochs_done_)) {
    total += step(batch) * batch.size();
    n += batch.size();
  }
  return n ? total / n : 0.0;
}

double GruTrainer::evaluate(const std::vector<GruSample>& samples) {
  torch::NoGradGuard no_grad;
  net_->eval();
  double total = 0;
  for (const auto& batch : batchesOf(samples, training_.batch_size)) {
    const Batch b = collate(batch, net_->params().steps);
    total += torch::smooth_l1_loss(net_->forward(b.feature, b.selected, b.target), b.expert).item<double>() *
             batch.size();
  }
  return samples.empty() ? 0.0 : total / samples.size();
}

std::vector<std::vector<Eigen::Vector2d>> GruTrainer::predict(const std::vector<GruSample>& samples) {
  torch::NoGradGuard no_grad;
  net_->eval();
  std::vector<std::vector<Eigen::Vector2d>> out;
  for (const auto& batch : batchesOf(samples, training_.batch_size)) {
    const Batch b = collate(batch, net_->params().steps);
    const torch::Tensor w = net_->forward(b.feature, b.selected, b.target).contiguous();
    const auto acc = w.accessor<float, 3>();
    for (int i = 0; i < acc.size(0); ++i) {
      std::vector<Eigen::Vector2d> points;
      for (int k = 0; k < acc.size(1); ++k) points.emplace_back(acc[i][k][0], acc[i][k][1]);
      out.push_back(std::move(points));
    }
  }
  return out;
}

void GruTrainer::save(const std::filesystem::path& checkpoint) const {
  GruRefinerNet net = net_;
  saveGruCheckpoint(net, checkpoint);
}

void GruTrainer::restore(const std::filesystem::path& checkpoint) {
  loadTorchWeights(net_, checkpoint, "GRU refiner");
}

void saveGruCheckpoint(GruRefinerNet& net, const std::filesystem::path& checkpoint) {
  saveTorchCheckpoint(net, checkpoint);
}

GruRefinerNet loadGruCheckpoint(const std::filesystem::path& checkpoint) {
  return loadTorchCheckpoint<GruRefinerNet, GruRefinerParams>(checkpoint, "GRU refiner");
}

namespace {
class GruRefiner : public Refiner {
 public:
  explicit GruRefiner(const std::string& checkpoint) : net_(loadGruCheckpoint(checkpoint)) {}
  std::string name() const override { return "gru"; }
  Trajectory refine(CostContext& ctx, const Trajectory& selected, float) const override {
    torch::NoGradGuard no_grad;
    const PlanningInput& in = ctx.input();
    const torch::Tensor feature = featureTensor(in, net_->params()).unsqueeze(0);
    const Eigen::Vector2d target = in.target.value_or(Eigen::Vector2d::Zero());
    const torch::Tensor t = torch::tensor({static_cast<float>(target.x()), static_cast<float>(target.y())}).view({1, 2});
    const torch::Tensor out =
        const_cast<GruRefinerNet&>(net_)->forward(feature, waypoints(selected, net_->params().steps).unsqueeze(0), t);
    return toTrajectory(out.squeeze(0).contiguous(), selected);
  }

 private:
  GruRefinerNet net_;
};
}  // namespace

std::unique_ptr<Refiner> makeGruRefiner(const RefinerSpec& spec) {
  if (spec.checkpoint.empty()) {
    throw std::invalid_argument("refiner 'gru' needs 'checkpoint' (a model trained by occloop train-gru)");
  }
  return std::make_unique<GruRefiner>(spec.checkpoint);
}

void registerGruRefiner() {
  registerBuiltinRefiners();
  refinerRegistry().add(kGruRefinerName, makeGruRefiner);
}

}  // namespace occloop
