#include "planning/gru/learned_cost_volume.hpp"

#include <algorithm>
#include <numeric>

#include "core/config/yaml_config.hpp"
#include "planning/gru/torch_checkpoint.hpp"
#include "planning/gru/batches.hpp"

namespace occloop {
namespace {
constexpr double kCoordinateScale = 1.0 / 50.0;  // metres -> the coordinate planes' units
constexpr double kInitialBias = -4.0;            // softplus(-4) = 0.018: x100 = 1.8 a pose at the start

// A CostVolume without values: what cellOf() needs.
CostVolume volumeShape(const BevGridSpec& grid, const LearnedCostVolumeParams& p) {
  CostVolume v;
  v.grid = grid;
  v.downsample = p.downsample;
  v.steps = p.steps;
  return v;
}
}  // namespace

LearnedCostVolumeNetImpl::LearnedCostVolumeNetImpl(const LearnedCostVolumeParams& p) : params_(p) {
  namespace nn = torch::nn;
  const int c = p.channels;
  nn::Conv2d head(nn::Conv2dOptions(c, p.steps, 1));
  torch::nn::init::constant_(head->bias, kInitialBias);
  body_ = register_module(
      "body", nn::Sequential(nn::Conv2d(nn::Conv2dOptions(p.in_channels + 3, c, 3).padding(1)), nn::ReLU(),
                             nn::Conv2d(nn::Conv2dOptions(c, c, 3).padding(2).dilation(2)), nn::ReLU(),
                             nn::Conv2d(nn::Conv2dOptions(c, c, 3).padding(1)), nn::ReLU(), head));
}

torch::Tensor LearnedCostVolumeNetImpl::forward(const torch::Tensor& input) {
  return torch::softplus(body_->forward(input));
}

torch::Tensor costVolumeInput(const PlanningInput& input, const LearnedCostVolumeParams& p) {
  const BevLayers& b = input.bev;
  if (b.steps + 2 != p.in_channels) {
    throw std::invalid_argument("learned cost volume: the BEV stack has " + std::to_string(b.steps + 2) +
                                " channels, the model expects " + std::to_string(p.in_channels));
  }
  if (p.downsample < 1 || b.grid.nx % p.downsample != 0 || b.grid.ny % p.downsample != 0) {
    throw std::invalid_argument("learned cost volume: the BEV grid is not divisible by downsample " +
                                std::to_string(p.downsample));
  }
  const CostVolume shape = volumeShape(b.grid, p);
  const auto cells = static_cast<std::size_t>(b.cells());
  torch::Tensor stack = torch::empty({p.in_channels, b.grid.ny, b.grid.nx});
  float* dst = stack.data_ptr<float>();
  std::copy(b.obstacle.begin(), b.obstacle.end(), dst);
  std::copy(b.drivable.begin(), b.drivable.end(), dst + b.steps * cells);
  std::copy(b.lane_divider.begin(), b.lane_divider.end(), dst + (b.steps + 1) * cells);
  if (p.downsample > 1) stack = torch::avg_pool2d(stack.unsqueeze(0), p.downsample).squeeze(0);
  const int rows = shape.rows(), cols = shape.cols();
  const double size = b.grid.resolution * p.downsample;
  const torch::Tensor x = (b.grid.min_x + (torch::arange(cols, torch::kFloat32) + 0.5) * size) * kCoordinateScale;
  const torch::Tensor y = (b.grid.min_y + (torch::arange(rows, torch::kFloat32) + 0.5) * size) * kCoordinateScale;
  const torch::Tensor planes =
      torch::stack({x.view({1, cols}).expand({rows, cols}), y.view({rows, 1}).expand({rows, cols}),
                    torch::full({rows, cols}, static_cast<float>(input.ego.speed * p.speed_scale))});
  return torch::cat({stack, planes}, 0);
}

CostVolume toCostVolume(const torch::Tensor& maps, const BevGridSpec& grid, int downsample) {
  const torch::Tensor m = maps.contiguous().to(torch::kFloat32);
  CostVolume v;
  v.grid = grid;
  v.downsample = downsample;
  v.steps = static_cast<int>(m.size(0));
  v.values.assign(m.data_ptr<float>(), m.data_ptr<float>() + m.numel());
  v.validate();
  return v;
}

CostVolumeExample makeCostVolumeExample(const SamplingPlanner& planner, const PlanningInput& input, const Plan& plan,
                                        const Trajectory& expert, const LearnedCostVolumeParams& params) {
  CostVolumeExample ex;
  ex.input = costVolumeInput(input, params);
  const CostVolume shape = volumeShape(input.bev.grid, params);
  const CandidateSet& all = plan.candidates;
  if (!planner.params().pruning.terms.empty()) {
    throw std::invalid_argument("learned cost volume: it needs every candidate's total, and the planner prunes (" +
                                std::to_string(plan.costs.scored) + " of " + std::to_string(all.size()) +
                                " candidates scored; pruning.terms must be empty)");
  }
  if (all.steps != params.steps || static_cast<int>(expert.size()) != params.steps) {
    throw std::invalid_argument("learned cost volume: " + std::to_string(params.steps) + " maps for candidates of " +
                                std::to_string(all.steps) + " and an expert of " + std::to_string(expert.size()) + " poses");
  }
  CandidateSet with_expert = all;
  with_expert.append(expert, static_cast<float>(input.ego.speed));
  CostContext ctx(input, planner.params().footprint);
  CostBreakdown scored;
  planner.score(ctx, with_expert, scored);
  ex.expert_fixed = scored.total.at(all.size());
  const auto n = static_cast<std::int64_t>(plan.allowed.size());
  std::vector<float> fixed, fixed_plan, margin;
  std::vector<std::int64_t> cells, expert_cells;
  for (int k = 0; k < params.steps; ++k) expert_cells.push_back(shape.cellOf(expert.points[k].x, expert.points[k].y));
  ex.candidates.steps = all.steps;
  ex.candidates.dt = all.dt;
  for (const int c : plan.allowed) {
    fixed.push_back(scored.total.at(c));
    fixed_plan.push_back(plan.costs.total.at(c));
    double sq = 0;
    for (int k = 0; k < all.steps; ++k) {
      const int q = all.index(c, k);
      cells.push_back(shape.cellOf(all.x[q], all.y[q]));
      const double dx = all.x[q] - expert.points[k].x, dy = all.y[q] - expert.points[k].y;
      sq += dx * dx + dy * dy;
    }
    margin.push_back(static_cast<float>(sq / all.steps));
    ex.candidates.append(all.trajectory(c), all.initial_speed[c]);
  }
  ex.fixed = torch::tensor(fixed);
  ex.fixed_plan = torch::tensor(fixed_plan);
  ex.margin = torch::tensor(margin);
  ex.cells = torch::tensor(cells).view({n, params.steps});
  ex.expert_cells = torch::tensor(expert_cells);
  return ex;
}

CostVolumeTrainer::CostVolumeTrainer(const LearnedCostVolumeParams& model, const CostVolumeTrainerParams& training,
                                     const VolumeTermParams& term)
    : net_(nullptr), training_(training), term_(term) {
  if (training.batch_size < 1) throw std::invalid_argument("learned cost volume: batch_size must be at least 1");
  torch::manual_seed(training.seed);  // weight initialisation draws from torch's generator
  net_ = LearnedCostVolumeNet(model);
  optimizer_ = std::make_unique<torch::optim::AdamW>(
      net_->parameters(), torch::optim::AdamWOptions(training.learning_rate).weight_decay(training.weight_decay));
}

// The learned_volume term at the given cells: maps (T, h, w), cells (..., T) -> (..., T).
torch::Tensor CostVolumeTrainer::volumeTerm(const torch::Tensor& maps, const torch::Tensor& cells) const {
  const auto steps = maps.size(0), per_map = maps.size(1) * maps.size(2);
  const torch::Tensor offset = torch::arange(steps, torch::kInt64) * per_map;
  const torch::Tensor values = maps.reshape({-1}).index_select(0, (cells + offset).reshape({-1})).view(cells.sizes());
  return torch::clamp(term_.factor * torch::clamp(values, 0.0, term_.volume_clamp), 0.0, term_.clamp);
}

torch::Tensor CostVolumeTrainer::batchLoss(const std::vector<const CostVolumeExample*>& batch) {
  std::vector<torch::Tensor> inputs;
  for (const CostVolumeExample* e : batch) inputs.push_back(e->input);
  const torch::Tensor maps = net_->forward(torch::stack(inputs));
  std::vector<torch::Tensor> per_sample;
  for (std::size_t b = 0; b < batch.size(); ++b) {
    const CostVolumeExample& e = *batch[b];
    const torch::Tensor v_c = volumeTerm(maps[b], e.cells), v_gt = volumeTerm(maps[b], e.expert_cells);
    const torch::Tensor diff = v_gt.unsqueeze(0) - v_c;  // (N, T)
    const torch::Tensor volume = training_.loss == "stp3" ? torch::relu(diff).sum(1) : diff.sum(1);
    per_sample.push_back(torch::relu(volume + (e.expert_fixed - e.fixed) + e.margin).max());
  }
  return 0.5 * torch::stack(per_sample).mean();
}

double CostVolumeTrainer::epoch(const std::vector<CostVolumeExample>& examples) {
  net_->train();
  double total = 0;
  for (const auto& batch : shuffledBatchesOf(examples, training_.batch_size, training_.seed, ++epochs_done_)) {
    optimizer_->zero_grad();
    const torch::Tensor loss = batchLoss(batch);
    loss.backward();
    torch::nn::utils::clip_grad_norm_(net_->parameters(), training_.grad_clip);
    optimizer_->step();
    total += loss.item<double>() * batch.size();
  }
  return examples.empty() ? 0.0 : total / examples.size();
}

double CostVolumeTrainer::evaluate(const std::vector<CostVolumeExample>& examples) {
  torch::NoGradGuard no_grad;
  net_->eval();
  double total = 0;
  for (const auto& batch : batchesOf(examples, training_.batch_size)) {
    total += batchLoss(batch).item<double>() * batch.size();
  }
  return examples.empty() ? 0.0 : total / examples.size();
}

std::vector<Trajectory> CostVolumeTrainer::select(const std::vector<CostVolumeExample>& examples) {
  torch::NoGradGuard no_grad;
  net_->eval();
  std::vector<Trajectory> out;
  for (const CostVolumeExample& e : examples) {
    const torch::Tensor maps = net_->forward(e.input.unsqueeze(0))[0];
    const torch::Tensor total = e.fixed_plan + volumeTerm(maps, e.cells).sum(1);
    out.push_back(e.candidates.trajectory(static_cast<int>(total.argmin().item<std::int64_t>())));
  }
  return out;
}

void CostVolumeTrainer::save(const std::filesystem::path& checkpoint) const {
  LearnedCostVolumeNet net = net_;
  saveCostVolumeCheckpoint(net, checkpoint);
}

void CostVolumeTrainer::restore(const std::filesystem::path& checkpoint) {
  loadTorchWeights(net_, checkpoint, "learned cost volume");
}

void saveCostVolumeCheckpoint(LearnedCostVolumeNet& net, const std::filesystem::path& checkpoint) {
  saveTorchCheckpoint(net, checkpoint);
}

LearnedCostVolumeNet loadCostVolumeCheckpoint(const std::filesystem::path& checkpoint) {
  return loadTorchCheckpoint<LearnedCostVolumeNet, LearnedCostVolumeParams>(checkpoint, "learned cost volume");
}

namespace {
class LearnedCostVolumeModel : public CostVolumeModel {
 public:
  explicit LearnedCostVolumeModel(const std::string& checkpoint) : net_(loadCostVolumeCheckpoint(checkpoint)) {}
  std::string name() const override { return "learned"; }
  CostVolume predict(const PlanningInput& input) const override {
    torch::NoGradGuard no_grad;
    const auto& p = net_->params();
    const torch::Tensor maps = const_cast<LearnedCostVolumeNet&>(net_)->forward(costVolumeInput(input, p).unsqueeze(0));
    return toCostVolume(maps[0], input.bev.grid, p.downsample);
  }

 private:
  LearnedCostVolumeNet net_;
};
}  // namespace

std::unique_ptr<CostVolumeModel> makeLearnedCostVolume(const CostVolumeSpec& spec) {
  if (spec.checkpoint.empty()) {
    throw std::invalid_argument("cost volume 'learned' needs 'checkpoint' (a model trained by occloop train-gru)");
  }
  return std::make_unique<LearnedCostVolumeModel>(spec.checkpoint);
}

void registerLearnedCostVolume() {
  costVolumeModelRegistry().add(kLearnedCostVolumeName, makeLearnedCostVolume);
}

}  // namespace occloop
