#include "perception/occnet/detection_head.hpp"

#include <cmath>
#include <string>

#include "core/math/linear_assignment.hpp"
#include "perception/occnet/heads.hpp"

namespace occloop {
namespace nn = torch::nn;

namespace {

// BEVFormer's head and assigner (see the header).
constexpr double kClassCostWeight = 2.0, kBoxCostWeight = 0.25;
constexpr int64_t kMatchedCodeEntries = 8;
constexpr double kVelocityCodeWeight = 0.2;
constexpr double kFocalGamma = 2.0, kFocalAlpha = 0.25, kFocalCostEps = 1e-12;
constexpr double kInverseSigmoidEps = 1e-5;
constexpr double kClassPrior = 0.01;  // the classification bias starts at log(p / (1 - p)), as BEVFormer's

torch::Tensor inverseSigmoid(const torch::Tensor& x) {
  const auto c = x.clamp(0.0, 1.0);
  return torch::log(c.clamp_min(kInverseSigmoidEps) / (1.0 - c).clamp_min(kInverseSigmoidEps));
}

nn::Sequential branch(int64_t dims, int64_t out, bool layer_norm) {
  nn::Sequential s;
  s->push_back(nn::Linear(dims, dims));
  if (layer_norm) s->push_back(nn::LayerNorm(nn::LayerNormOptions({dims})));
  s->push_back(nn::ReLU(true));
  s->push_back(nn::Linear(dims, out));
  return s;
}

// The L1 weights of the code entries.
torch::Tensor codeWeights(const torch::TensorOptions& o) {
  auto w = torch::ones({kBoxCodeSize}, o);
  w.slice(0, 8, 10).fill_(kVelocityCodeWeight);
  return w;
}

}  // namespace

DetectionHeadImpl::DetectionHeadImpl(const DetectionHeadOptions& o) : options_(o) {
  const int64_t c = o.embed_dims;
  query_embed_ = register_module("query_embed", nn::Embedding(o.queries, 2 * c));
  reference_ = register_module("reference", nn::Linear(c, 3));
  for (int64_t l = 0; l < o.layers; ++l) {
    const std::string p = "layer" + std::to_string(l) + "_";  // module names cannot hold dots
    Layer layer;
    layer.self_attention = register_module(p + "self_attention", nn::MultiheadAttention(nn::MultiheadAttentionOptions(c, o.heads)));
    DeformableAttentionOptions d;
    d.embed_dims = c;
    d.heads = o.heads;
    d.points = o.points;
    d.spatial_dims = 2;
    layer.cross_attention = register_module(p + "cross_attention", DeformableAttention(d));
    layer.ffn = register_module(p + "ffn", nn::Sequential(nn::Linear(c, o.ffn_dims), nn::ReLU(true), nn::Linear(o.ffn_dims, c)));
    layer.norm1 = register_module(p + "norm1", nn::LayerNorm(nn::LayerNormOptions({c})));
    layer.norm2 = register_module(p + "norm2", nn::LayerNorm(nn::LayerNormOptions({c})));
    layer.norm3 = register_module(p + "norm3", nn::LayerNorm(nn::LayerNormOptions({c})));
    layer.classify = register_module(p + "classify", branch(c, o.classes, true));
    {
      torch::NoGradGuard no_grad;
      layer.classify->ptr<nn::LinearImpl>(layer.classify->size() - 1)->bias.fill_(std::log(kClassPrior / (1.0 - kClassPrior)));
    }
    layer.regress = register_module(p + "regress", branch(c, kBoxCodeSize, false));
    layers_.push_back(layer);
  }
}

DetectionOutput DetectionHeadImpl::forward(const torch::Tensor& bev) {
  const auto& r = options_.range;
  const int64_t n = bev.size(0), c = options_.embed_dims;
  const auto embed = query_embed_->weight.unsqueeze(0).expand({n, -1, -1});
  const auto pos = embed.narrow(2, 0, c);
  auto query = embed.narrow(2, c, c);
  auto reference = torch::sigmoid(reference_->forward(pos));  // (N, Q, 3)
  const auto low = torch::tensor({r[0], r[1], r[2]}, bev.options());
  const auto extent = torch::tensor({r[3] - r[0], r[4] - r[1], r[5] - r[2]}, bev.options());
  DetectionOutput out;
  for (auto& layer : layers_) {
    const auto q = (query + pos).transpose(0, 1);  // (Q, N, C) for MultiheadAttention
    const auto attended = std::get<0>(layer.self_attention->forward(q, q, query.transpose(0, 1))).transpose(0, 1);
    query = layer.norm1->forward(query + attended);
    query = layer.norm2->forward(query + layer.cross_attention->forward(query + pos, reference.narrow(2, 0, 2), bev));
    query = layer.norm3->forward(query + layer.ffn->forward(query));
    out.logits.push_back(layer.classify->forward(query));
    const auto raw = layer.regress->forward(query);
    // The refined reference point: x, y from code entries 0, 1 and z from entry 4.
    const auto offsets = torch::cat({raw.narrow(2, 0, 2), raw.narrow(2, 4, 1)}, 2);
    const auto refined = torch::sigmoid(inverseSigmoid(reference) + offsets);
    const auto centre = refined * extent + low;
    out.codes.push_back(torch::cat({centre.narrow(2, 0, 2), raw.narrow(2, 2, 2), centre.narrow(2, 2, 1),
                                    raw.narrow(2, 5, kBoxCodeSize - 5)}, 2));
    reference = refined.detach();
  }
  return out;
}

std::array<float, kBoxCodeSize> encodeBox(const Box3D& b) {
  const double yaw = b.yaw();
  const double vx = std::isfinite(b.velocity.x()) ? b.velocity.x() : 0.0;
  const double vy = std::isfinite(b.velocity.y()) ? b.velocity.y() : 0.0;
  const double code[kBoxCodeSize] = {b.center.x(), b.center.y(), std::log(b.width()), std::log(b.length()), b.center.z(),
                                     std::log(b.height()), std::sin(yaw), std::cos(yaw), vx, vy};
  std::array<float, kBoxCodeSize> out{};
  for (int i = 0; i < kBoxCodeSize; ++i) out[static_cast<std::size_t>(i)] = static_cast<float>(code[i]);
  return out;
}

Box3D decodeBox(const float* code) {
  Box3D b;
  b.center = {code[0], code[1], code[4]};
  b.size = {std::exp(code[3]), std::exp(code[2]), std::exp(code[5])};  // length, width, height
  b.rotation = quaternionFromYaw(std::atan2(code[6], code[7]));
  b.velocity = {code[8], code[9], 0.0};
  return b;
}

DetectionTargets detectionTargets(const std::vector<Box3D>& boxes, const std::array<double, 6>& r) {
  std::vector<float> codes;
  std::vector<int64_t> labels;
  for (const Box3D& b : boxes) {
    const auto c = detectionClassOfCategory(b.category);
    if (!c || b.center.x() < r[0] || b.center.x() > r[3] || b.center.y() < r[1] || b.center.y() > r[4]) continue;
    if ((b.size.array() <= 0.0).any()) continue;
    const auto code = encodeBox(b);
    codes.insert(codes.end(), code.begin(), code.end());
    labels.push_back(static_cast<int64_t>(*c));
  }
  const auto m = static_cast<int64_t>(labels.size());
  return {torch::tensor(codes, torch::kFloat32).view({m, kBoxCodeSize}), torch::tensor(labels, torch::kInt64).view({m})};
}

std::vector<std::pair<int64_t, int64_t>> matchDetections(const torch::Tensor& logits, const torch::Tensor& codes,
                                                         const DetectionTargets& t) {
  if (t.size() == 0) return {};
  torch::NoGradGuard no_grad;
  const auto p = torch::sigmoid(logits.to(torch::kFloat64));
  const auto neg = -(1.0 - p + kFocalCostEps).log() * (1.0 - kFocalAlpha) * p.pow(kFocalGamma);
  const auto pos = -(p + kFocalCostEps).log() * kFocalAlpha * (1.0 - p).pow(kFocalGamma);
  const auto labels = t.labels.to(logits.device());
  const auto class_cost = pos.index_select(1, labels) - neg.index_select(1, labels);  // (Q, M)
  const auto box_cost = torch::cdist(codes.narrow(1, 0, kMatchedCodeEntries).to(torch::kFloat64),
                                     t.codes.narrow(1, 0, kMatchedCodeEntries).to(logits.device(), torch::kFloat64), 1.0);
  const auto cost = (class_cost * kClassCostWeight + box_cost * kBoxCostWeight).to(torch::kCPU).contiguous();
  const Eigen::MatrixXd m = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      cost.data_ptr<double>(), cost.size(0), cost.size(1));
  const Assignment a = solveLinearAssignment(m);
  std::vector<std::pair<int64_t, int64_t>> pairs;
  for (std::size_t i = 0; i < a.rows.size(); ++i) pairs.emplace_back(a.rows[i], a.cols[i]);
  return pairs;
}

DetectionLossSums detectionLossSums(const DetectionOutput& out, int64_t row, const DetectionTargets& t) {
  DetectionLossSums s;
  const auto& device = out.logits.front().device();
  const auto target_codes = t.size() > 0 ? t.codes.to(device) : torch::Tensor();
  for (std::size_t l = 0; l < out.logits.size(); ++l) {
    const auto logits = out.logits[l][row], codes = out.codes[l][row];  // (Q, K), (Q, code)
    const int64_t classes = logits.size(1);
    auto labels = torch::full({logits.size(0)}, classes, torch::TensorOptions().dtype(torch::kInt64).device(device));
    torch::Tensor regression = torch::zeros({}, logits.options());
    const auto pairs = matchDetections(logits, codes, t);
    if (!pairs.empty()) {
      std::vector<int64_t> queries, targets;
      for (const auto& [q, j] : pairs) queries.push_back(q), targets.push_back(j);
      const auto qi = torch::tensor(queries, torch::kInt64).to(device), ti = torch::tensor(targets, torch::kInt64).to(device);
      labels.index_put_({qi}, t.labels.to(device).index_select(0, ti));
      regression = ((codes.index_select(0, qi) - target_codes.index_select(0, ti)).abs() * codeWeights(logits.options())).sum();
    }
    // sigmoidFocalLoss reads (N, K, ...) logits and labels with K as "no class".
    const auto focal = sigmoidFocalLoss(logits.t().unsqueeze(0), labels.unsqueeze(0), {kFocalGamma, kFocalAlpha}, 1.0);
    s.classification = s.classification.defined() ? s.classification + focal : focal;
    s.regression = s.regression.defined() ? s.regression + regression : regression;
  }
  return s;
}

std::vector<Detection> decodeDetections(const DetectionOutput& out, int64_t row, int64_t max_boxes) {
  const auto scores = torch::sigmoid(out.logits.back()[row]).to(torch::kCPU, torch::kFloat32).contiguous();
  const auto codes = out.codes.back()[row].to(torch::kCPU, torch::kFloat32).contiguous();
  const int64_t classes = scores.size(1);
  const auto flat = scores.flatten();
  const auto top = flat.topk(std::min<int64_t>(max_boxes, flat.numel()));
  const auto values = std::get<0>(top).contiguous(), index = std::get<1>(top).contiguous();
  std::vector<Detection> dets;
  for (int64_t i = 0; i < values.size(0); ++i) {
    const int64_t k = index[i].item<int64_t>();
    Detection d;
    d.box = decodeBox(codes[k / classes].data_ptr<float>());
    d.name = static_cast<DetectionClass>(k % classes);
    d.score = values[i].item<double>();
    dets.push_back(d);
  }
  return dets;
}

}  // namespace occloop
