#include "perception/occnet/bev_encoder.hpp"

#include <stdexcept>

namespace occloop {
namespace nn = torch::nn;

namespace {
constexpr int64_t kQueue = 2;  // BEVFormer's BEV queue: the previous BEV and the current queries
}  // namespace

torch::Tensor bevReferencePoints(int64_t h, int64_t w) {
  const auto opts = torch::TensorOptions().dtype(torch::kFloat32);
  const auto ys = torch::arange(h, opts).add(0.5).div(static_cast<double>(h));
  const auto xs = torch::arange(w, opts).add(0.5).div(static_cast<double>(w));
  const auto mesh = torch::meshgrid({ys, xs}, "ij");
  return torch::stack({mesh[1], mesh[0]}, -1).reshape({h * w, 2});
}

TemporalSelfAttentionImpl::TemporalSelfAttentionImpl(const BevAttentionOptions& o) : options_(o) {
  const int64_t samples = kQueue * o.heads * o.points;
  sampling_offsets = register_module("sampling_offsets", nn::Linear(2 * o.embed_dims, samples * 2));
  attention_weights = register_module("attention_weights", nn::Linear(2 * o.embed_dims, samples));
  value_proj = register_module("value_proj", nn::Linear(o.embed_dims, o.embed_dims));
  output_proj = register_module("output_proj", nn::Linear(o.embed_dims, o.embed_dims));
  initDeformableSampling(sampling_offsets, attention_weights, o.heads, kQueue, o.points);
}

torch::Tensor TemporalSelfAttentionImpl::forward(const torch::Tensor& query, const torch::Tensor& previous,
                                                 int64_t h, int64_t w) {
  const auto& o = options_;
  const int64_t n = query.size(0), q = query.size(1), c = o.embed_dims;
  if (q != h * w) throw std::invalid_argument("temporal self-attention: the queries are not an H x W BEV");
  const auto current_map = query.transpose(1, 2).reshape({n, c, h, w});
  const torch::Tensor prev_map = previous.defined() ? previous : current_map;
  const auto prev_at_query = prev_map.flatten(2).transpose(1, 2);  // (N, Q, C)
  const auto offset_query = torch::cat({prev_at_query, query}, -1);
  const auto offsets = sampling_offsets->forward(offset_query).view({n, q, o.heads, kQueue, 1, o.points, 2});
  const auto weights =
      attention_weights->forward(offset_query).view({n, q, o.heads, kQueue, 1, o.points}).softmax(-1);
  const auto ref = bevReferencePoints(h, w).to(query.options()).unsqueeze(0).expand({n, q, 2});
  torch::Tensor sum;
  int64_t b = 0;
  for (const auto& map : {prev_map, current_map}) {
    const auto projected =
        value_proj->forward(map.flatten(2).transpose(1, 2)).transpose(1, 2).reshape({n, c, h, w});
    const auto out = deformableSample({projected}, ref, offsets.select(3, b), weights.select(3, b));
    sum = b == 0 ? out : sum + out;
    ++b;
  }
  return query + output_proj->forward(sum / static_cast<double>(kQueue));
}

SpatialCrossAttentionImpl::SpatialCrossAttentionImpl(const BevAttentionOptions& o) {
  DeformableAttentionOptions da;
  da.embed_dims = o.embed_dims;
  da.heads = o.heads;
  da.points = o.points * o.anchors;
  da.spatial_dims = 2;
  da.levels = o.levels;
  da.output_projection = false;  // averaged over the cameras first, then projected once
  attention_ = register_module("attention", DeformableAttention(da));
  output_proj = register_module("output_proj", nn::Linear(o.embed_dims, o.embed_dims));
}

torch::Tensor SpatialCrossAttentionImpl::forward(const torch::Tensor& query,
                                                 const std::vector<torch::Tensor>& features,
                                                 const torch::Tensor& uv, const torch::Tensor& mask) {
  const int64_t cams = uv.size(0);
  torch::Tensor sum = torch::zeros_like(query);
  torch::Tensor count = torch::zeros({query.size(0), query.size(1), 1}, query.options());
  for (int64_t cam = 0; cam < cams; ++cam) {
    const auto seen = mask[cam].any(-1, true).to(query.dtype());  // (N, Q, 1)
    if (seen.sum().item<double>() == 0) continue;
    std::vector<torch::Tensor> levels;
    for (const auto& f : features) levels.push_back(f.select(1, cam));
    sum = sum + attention_->forward(query, uv[cam], levels) * seen;
    count = count + seen;
  }
  return query + output_proj->forward(sum / count.clamp_min(1.0));
}

BevEncoderLayerImpl::BevEncoderLayerImpl(const BevAttentionOptions& o) {
  temporal_ = register_module("temporal", TemporalSelfAttention(o));
  spatial_ = register_module("spatial", SpatialCrossAttention(o));
  ffn_ = register_module("ffn", nn::Sequential(nn::Linear(o.embed_dims, o.ffn_dims), nn::ReLU(true),
                                               nn::Linear(o.ffn_dims, o.embed_dims)));
  norm1_ = register_module("norm1", nn::LayerNorm(nn::LayerNormOptions({o.embed_dims})));
  norm2_ = register_module("norm2", nn::LayerNorm(nn::LayerNormOptions({o.embed_dims})));
  norm3_ = register_module("norm3", nn::LayerNorm(nn::LayerNormOptions({o.embed_dims})));
}

torch::Tensor BevEncoderLayerImpl::forward(const torch::Tensor& query, const torch::Tensor& previous,
                                           int64_t h, int64_t w, const std::vector<torch::Tensor>& features,
                                           const torch::Tensor& uv, const torch::Tensor& mask) {
  auto x = norm1_->forward(temporal_->forward(query, previous, h, w));
  x = norm2_->forward(spatial_->forward(x, features, uv, mask));
  return norm3_->forward(x + ffn_->forward(x));
}

}  // namespace occloop
