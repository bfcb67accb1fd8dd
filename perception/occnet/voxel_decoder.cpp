#include "perception/occnet/voxel_decoder.hpp"

#include <stdexcept>
#include <string>

#include "perception/occnet/camera_projection.hpp"

namespace occloop {
namespace nn = torch::nn;

ColumnLiftImpl::ColumnLiftImpl(int64_t in_width, int64_t z_out, int64_t c_out) : z_out_(z_out), c_out_(c_out) {
  linear_ = register_module("linear", nn::Linear(in_width, z_out * c_out));
  norm_ = register_module("norm", nn::LayerNorm(nn::LayerNormOptions({z_out * c_out})));
}

torch::Tensor ColumnLiftImpl::forward(const torch::Tensor& volume) {
  const int64_t n = volume.size(0), h = volume.size(-2), w = volume.size(-1);
  const auto columns = volume.reshape({n, -1, h, w}).permute({0, 2, 3, 1});  // (N, H, W, Z C) z-major
  const auto lifted = norm_->forward(torch::relu(linear_->forward(columns)));
  return lifted.view({n, h, w, z_out_, c_out_}).permute({0, 4, 3, 1, 2});  // (N, C, Z, H, W)
}

VoxelPositionalEmbeddingImpl::VoxelPositionalEmbeddingImpl(int64_t z, int64_t h, int64_t w, int64_t c) {
  x_ = register_module("x", nn::Embedding(w, c));
  y_ = register_module("y", nn::Embedding(h, c));
  z_ = register_module("z", nn::Embedding(z, c));
}

torch::Tensor VoxelPositionalEmbeddingImpl::forward() {
  const int64_t w = x_->weight.size(0), h = y_->weight.size(0), z = z_->weight.size(0), c = x_->weight.size(1);
  const auto sum = x_->weight.view({1, 1, w, c}) + y_->weight.view({1, h, 1, c}) + z_->weight.view({z, 1, 1, c});
  return sum.reshape({z * h * w, c});
}

torch::Tensor runVoxelLayers(std::vector<QueryLayer>& layers, const torch::Tensor& queries, const GridShape& shape,
                             const GridRange& range, int64_t anchors, const CameraFeatures& cameras,
                             const std::vector<torch::Tensor>& levels, const torch::Tensor& previous) {
  const int64_t n = queries.size(0), c = queries.size(2);
  const auto points = voxelPoints(shape[0], shape[1], shape[2], anchors, range)
                          .to(queries.device())
                          .unsqueeze(0)
                          .expand({n, -1, -1, -1});
  const auto hits = projectIntoFeatures(points, cameras);
  auto x = queries;
  for (auto& layer : layers) x = layer->forward(x, previous, shape, levels, hits.uv, hits.mask);
  return x.transpose(1, 2).reshape({n, c, shape[0], shape[1], shape[2]});
}

VoxelDecoderImpl::VoxelDecoderImpl(const VoxelDecoderOptions& o) : options_(o) {
  if (o.z.empty() || o.z.size() != o.channels.size() || o.layers_per_stage < 1) {
    throw std::invalid_argument("voxel decoder: one height and one width per stage, at least one layer a stage");
  }
  int64_t in_width = o.bev_dims;  // the BEV: one "voxel" of bev_dims per cell
  for (std::size_t i = 0; i < o.z.size(); ++i) {
    const std::string stage = std::to_string(i);
    lifts_.push_back(register_module("lift" + stage, ColumnLift(in_width, o.z[i], o.channels[i])));
    positions_.push_back(register_module("position" + stage,
                                         VoxelPositionalEmbedding(o.z[i], o.bev_h, o.bev_w, o.channels[i])));
    image_maps_.push_back(register_module("image_map" + stage, nn::Linear(o.image_dims, o.channels[i])));
    AttentionLayerOptions layer;
    layer.embed_dims = o.channels[i];
    layer.heads = o.heads;
    layer.temporal_points = o.temporal_points;
    layer.spatial_points = o.spatial_points;
    layer.levels = o.levels;
    layer.anchors = o.anchors;
    layer.ffn_dims = o.ffn_ratio * o.channels[i];
    layer.spatial_dims = 3;
    layers_.emplace_back();
    for (int64_t j = 0; j < o.layers_per_stage; ++j) {
      layers_.back().push_back(
          register_module("stage" + stage + "_layer" + std::to_string(j), QueryLayer(layer)));
    }
    in_width = o.z[i] * o.channels[i];
  }
}

std::vector<torch::Tensor> VoxelDecoderImpl::forward(const torch::Tensor& bev, const CameraFeatures& cameras,
                                                     const std::vector<torch::Tensor>& previous) {
  const auto& o = options_;
  if (!previous.empty() && previous.size() != o.z.size()) {
    throw std::invalid_argument("voxel decoder: the previous frame has " + std::to_string(previous.size()) +
                                " stage volumes, " + std::to_string(o.z.size()) + " stages here");
  }
  std::vector<torch::Tensor> stages;
  torch::Tensor x = bev;
  for (std::size_t i = 0; i < o.z.size(); ++i) {
    const TimedPart timed(times_, "voxel stage Z=" + std::to_string(o.z[i]));
    const auto volume = lifts_[i]->forward(x);  // (N, C_i, Z_i, H, W)
    const int64_t n = volume.size(0), c = volume.size(1);
    const auto queries = volume.reshape({n, c, -1}).transpose(1, 2) + positions_[i]->forward().unsqueeze(0);
    std::vector<torch::Tensor> levels;
    for (const auto& f : cameras.levels) {
      levels.push_back(torch::relu(image_maps_[i]->forward(f.movedim(2, -1))).movedim(-1, 2));
    }
    x = runVoxelLayers(layers_[i], queries, {o.z[i], o.bev_h, o.bev_w}, o.range, o.anchors, cameras, levels,
                       previous.empty() ? torch::Tensor() : previous[i]);
    stages.push_back(x);
  }
  return stages;
}

}  // namespace occloop
