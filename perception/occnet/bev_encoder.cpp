#include "perception/occnet/bev_encoder.hpp"

#include <stdexcept>
#include <string>

#include "perception/occnet/camera_projection.hpp"

namespace occloop {
namespace nn = torch::nn;

namespace {
constexpr int64_t kQueue = 2;  // BEVFormer's BEV queue: the previous features and the current queries

int64_t cells(const GridShape& shape) {
  int64_t n = 1;
  for (const int64_t s : shape) n *= s;
  return n;
}
}  // namespace

torch::Tensor gridReferencePoints(const GridShape& shape) {
  const auto opts = torch::TensorOptions().dtype(torch::kFloat32);
  std::vector<torch::Tensor> axes;  // memory order
  for (const int64_t s : shape) axes.push_back(torch::arange(s, opts).add(0.5).div(static_cast<double>(s)));
  auto mesh = torch::meshgrid(axes, "ij");
  std::vector<torch::Tensor> xyz(mesh.rbegin(), mesh.rend());  // x (last axis) first
  return torch::stack(xyz, -1).reshape({cells(shape), static_cast<int64_t>(shape.size())});
}

TemporalSelfAttentionImpl::TemporalSelfAttentionImpl(const AttentionLayerOptions& o) : options_(o) {
  const int64_t samples = kQueue * o.heads * o.temporal_points;
  sampling_offsets =
      register_module("sampling_offsets", nn::Linear(2 * o.embed_dims, samples * o.spatial_dims));
  attention_weights = register_module("attention_weights", nn::Linear(2 * o.embed_dims, samples));
  value_proj = register_module("value_proj", nn::Linear(o.embed_dims, o.embed_dims));
  output_proj = register_module("output_proj", nn::Linear(o.embed_dims, o.embed_dims));
  initDeformableSampling(sampling_offsets, attention_weights, o.heads, kQueue, o.temporal_points);
}

torch::Tensor TemporalSelfAttentionImpl::forward(const torch::Tensor& query, const torch::Tensor& previous,
                                                 const GridShape& shape) {
  const auto& o = options_;
  const int64_t n = query.size(0), q = query.size(1), c = o.embed_dims, d = o.spatial_dims;
  if (static_cast<int64_t>(shape.size()) != d || q != cells(shape)) {
    throw std::invalid_argument("temporal self-attention: the queries are not a grid of " +
                                std::to_string(d) + " dimensions of the given shape");
  }
  std::vector<int64_t> map_shape = {n, c};
  map_shape.insert(map_shape.end(), shape.begin(), shape.end());
  const auto current_map = query.transpose(1, 2).reshape(map_shape);
  const torch::Tensor prev_map = previous.defined() ? previous : current_map;
  const auto prev_at_query = prev_map.flatten(2).transpose(1, 2);  // (N, Q, C)
  const auto offset_query = torch::cat({prev_at_query, query}, -1);
  const auto offsets = sampling_offsets->forward(offset_query).view({n, q, o.heads, kQueue, 1, o.temporal_points, d});
  const auto weights =
      attention_weights->forward(offset_query).view({n, q, o.heads, kQueue, 1, o.temporal_points}).softmax(-1);
  const auto ref = gridReferencePoints(shape).to(query.options()).unsqueeze(0).expand({n, q, d});
  const auto queue_offsets = offsets.unbind(3), queue_weights = weights.unbind(3);  // one gradient copy, not one per select
  torch::Tensor sum;
  std::size_t b = 0;
  for (const auto& map : {prev_map, current_map}) {
    const auto projected = value_proj->forward(map.flatten(2).transpose(1, 2)).transpose(1, 2).reshape(map_shape);
    const auto out = deformableSample({projected}, ref, queue_offsets[b], queue_weights[b]);
    sum = b == 0 ? out : sum + out;
    ++b;
  }
  return query + output_proj->forward(sum / static_cast<double>(kQueue));
}

SpatialCrossAttentionImpl::SpatialCrossAttentionImpl(const AttentionLayerOptions& o) {
  if (o.spatial_points % o.anchors != 0) {
    throw std::invalid_argument("spatial cross-attention: " + std::to_string(o.spatial_points) +
                                " points do not split over " + std::to_string(o.anchors) + " anchors");
  }
  DeformableAttentionOptions da;
  da.embed_dims = o.embed_dims;
  da.heads = o.heads;
  da.points = o.spatial_points;
  da.spatial_dims = 2;
  da.levels = o.levels;
  da.output_projection = false;  // averaged over the cameras first, then projected once
  attention_ = register_module("attention", DeformableAttention(da));
  output_proj = register_module("output_proj", nn::Linear(o.embed_dims, o.embed_dims));
}

torch::Tensor SpatialCrossAttentionImpl::forward(const torch::Tensor& query,
                                                 const std::vector<torch::Tensor>& features,
                                                 const torch::Tensor& uv, const torch::Tensor& mask) {
  const int64_t n = query.size(0), q = query.size(1), cams = uv.size(0);
  std::vector<torch::Tensor> outputs;
  for (int64_t b = 0; b < n; ++b) {
    auto sum = torch::zeros({q, query.size(2)}, query.options());
    auto count = torch::zeros({q, 1}, query.options());
    for (int64_t cam = 0; cam < cams; ++cam) {
      // Only the queries this camera sees: BEVFormer's rebatch, about 1/cams of the work.
      const auto seen = mask[cam][b].any(-1).nonzero().squeeze(1);
      if (seen.numel() == 0) continue;
      std::vector<torch::Tensor> levels;
      for (const auto& f : features) levels.push_back(f.select(1, cam).narrow(0, b, 1));
      const auto out = attention_->forward(query[b].index_select(0, seen).unsqueeze(0),
                                           uv[cam][b].index_select(0, seen).unsqueeze(0), levels);
      sum = sum.index_add(0, seen, out[0]);
      count = count.index_add(0, seen, torch::ones({seen.numel(), 1}, query.options()));
    }
    outputs.push_back(sum / count.clamp_min(1.0));
  }
  return query + output_proj->forward(torch::stack(outputs));
}

QueryLayerImpl::QueryLayerImpl(const AttentionLayerOptions& o) {
  temporal_ = register_module("temporal", TemporalSelfAttention(o));
  spatial_ = register_module("spatial", SpatialCrossAttention(o));
  ffn_ = register_module("ffn", nn::Sequential(nn::Linear(o.embed_dims, o.ffn_dims), nn::ReLU(true),
                                               nn::Linear(o.ffn_dims, o.embed_dims)));
  norm1_ = register_module("norm1", nn::LayerNorm(nn::LayerNormOptions({o.embed_dims})));
  norm2_ = register_module("norm2", nn::LayerNorm(nn::LayerNormOptions({o.embed_dims})));
  norm3_ = register_module("norm3", nn::LayerNorm(nn::LayerNormOptions({o.embed_dims})));
}

torch::Tensor QueryLayerImpl::forward(const torch::Tensor& query, const torch::Tensor& previous,
                                      const GridShape& shape, const std::vector<torch::Tensor>& features,
                                      const torch::Tensor& uv, const torch::Tensor& mask) {
  auto x = norm1_->forward(temporal_->forward(query, previous, shape));
  x = norm2_->forward(spatial_->forward(x, features, uv, mask));
  return norm3_->forward(x + ffn_->forward(x));
}

CameraHits projectIntoFeatures(const torch::Tensor& points, const CameraFeatures& cameras) {
  CameraHits hits = projectToCameras(points, cameras.img_from_frame, cameras.image_hw);
  const auto& [h, w] = cameras.image_hw;
  const auto& [ph, pw] = cameras.padded_hw;
  if (ph != h || pw != w) {
    const auto scale = torch::tensor({static_cast<float>(w) / static_cast<float>(pw), static_cast<float>(h) / static_cast<float>(ph)},
                                     hits.uv.options());
    hits.uv = hits.uv * scale;
  }
  return hits;
}

torch::Tensor learnedPositionalEmbedding(const nn::Embedding& rows, const nn::Embedding& cols) {
  const int64_t h = rows->weight.size(0), w = cols->weight.size(0);
  const auto row = rows->weight.unsqueeze(1).expand({h, w, rows->weight.size(1)});
  const auto col = cols->weight.unsqueeze(0).expand({h, w, cols->weight.size(1)});
  return torch::cat({col, row}, -1).reshape({h * w, -1});
}

BevEncoderImpl::BevEncoderImpl(const BevEncoderOptions& o) : options_(o) {
  const int64_t c = o.layer.embed_dims;
  if (o.layer.spatial_dims != 2 || c % 2 != 0 || o.layers < 1) {
    throw std::invalid_argument("BEV encoder: 2-D layers of an even width, at least one");
  }
  queries_ = register_module("queries", nn::Embedding(o.bev_h * o.bev_w, c));
  row_embed_ = register_module("row_embed", nn::Embedding(o.bev_h, c / 2));
  col_embed_ = register_module("col_embed", nn::Embedding(o.bev_w, c / 2));
  for (int64_t i = 0; i < o.layers; ++i) {
    layers_.push_back(register_module("layer" + std::to_string(i), QueryLayer(o.layer)));
  }
}

std::vector<double> BevEncoderImpl::pillarHeights() const {
  const auto& r = options_.range;
  const int64_t anchors = options_.layer.anchors;
  const double z = r[5] - r[2];
  std::vector<double> heights;
  for (int64_t j = 0; j < anchors; ++j) {
    const double t = anchors == 1 ? 0.5 * z : 0.5 + (z - 1.0) * static_cast<double>(j) / static_cast<double>(anchors - 1);
    heights.push_back(r[2] + t);
  }
  return heights;
}

torch::Tensor BevEncoderImpl::forward(const CameraFeatures& cameras, const torch::Tensor& previous) {
  const auto& o = options_;
  const int64_t n = cameras.img_from_frame.size(0);
  const auto& r = o.range;
  const auto points = pillarPoints(o.bev_h, o.bev_w, pillarHeights(), {r[0], r[1], r[3], r[4]})
                          .to(cameras.img_from_frame.device())
                          .unsqueeze(0)
                          .expand({n, -1, -1, -1});
  const auto hits = projectIntoFeatures(points, cameras);
  auto x = (queries_->weight + learnedPositionalEmbedding(row_embed_, col_embed_)).unsqueeze(0).expand({n, -1, -1});
  const GridShape shape = {o.bev_h, o.bev_w};
  for (auto& layer : layers_) x = layer->forward(x, previous, shape, cameras.levels, hits.uv, hits.mask);
  return x.transpose(1, 2).reshape({n, o.layer.embed_dims, o.bev_h, o.bev_w});
}

}  // namespace occloop
