#pragma once
// OccNet's cascade voxel decoder (reference.md section 3): the BEV is lifted to a coarse voxel
// volume and refined stage by stage, each finer in height.
//
// Stage i holds a volume of Z_i x H x W voxels of C_i channels. Its queries come from the previous
// stage (the BEV for the first) by a lift: per BEV cell the (Z * C) column is reshaped into one
// vector, Linear(Z_{i-1} C_{i-1} -> Z_i C_i), ReLU and LayerNorm, and split into Z_i voxels, plus
// a learned positional embedding (x, y and z embeddings of C_i, summed, as the reference). Then
// `layers_per_stage` query layers (bev_encoder.hpp) in 3-D: voxel temporal self-attention by 3-D
// deformable attention over the previous frame's stage-i volume (aligned by ego motion) and the
// current queries; voxel spatial cross-attention from `anchors` points inside each voxel projected
// into the cameras, on the image features mapped to C_i by Linear + ReLU (one map per stage).

#include <torch/torch.h>

#include <vector>

#include "perception/occnet/bev_encoder.hpp"
#include "perception/occnet/part_times.hpp"

namespace occloop {

struct VoxelDecoderOptions {
  int64_t bev_dims = 256;
  int64_t image_dims = 256;  // FPN channels
  std::vector<int64_t> z = {2, 4, 8, 16};
  std::vector<int64_t> channels = {128, 128, 64, 64};
  int64_t layers_per_stage = 1;
  int64_t heads = 8;
  int64_t temporal_points = 4;
  int64_t spatial_points = 8;
  int64_t anchors = 4;
  int64_t levels = 4;
  int64_t ffn_ratio = 2;  // a stage's feed-forward width: ffn_ratio * C_i
  int64_t bev_h = 200;
  int64_t bev_w = 200;
  GridRange range{-50.0, -50.0, -5.0, 50.0, 50.0, 3.0};
};

// A column lift: (N, C_in, Z_in, H, W) (or a BEV, (N, C_in, H, W)) -> (N, C_out, Z_out, H, W) by
// Linear(Z_in C_in -> Z_out C_out), ReLU and LayerNorm on each BEV cell's column.
class ColumnLiftImpl : public torch::nn::Module {
 public:
  ColumnLiftImpl(int64_t in_width, int64_t z_out, int64_t c_out);
  torch::Tensor forward(const torch::Tensor& volume);

 private:
  int64_t z_out_, c_out_;
  torch::nn::Linear linear_{nullptr};
  torch::nn::LayerNorm norm_{nullptr};
};
TORCH_MODULE(ColumnLift);

// Learned x, y and z embeddings of C channels each, summed per voxel: (Z*H*W, C), z-major.
class VoxelPositionalEmbeddingImpl : public torch::nn::Module {
 public:
  VoxelPositionalEmbeddingImpl(int64_t z, int64_t h, int64_t w, int64_t channels);
  torch::Tensor forward();

 private:
  torch::nn::Embedding x_{nullptr}, y_{nullptr}, z_{nullptr};
};
TORCH_MODULE(VoxelPositionalEmbedding);

class VoxelDecoderImpl : public torch::nn::Module {
 public:
  explicit VoxelDecoderImpl(const VoxelDecoderOptions& options);
  // bev (N, bev_dims, H, W); `previous` the previous frame's stage volumes aligned to this frame
  // (one per stage), or empty. Returns each stage's volume (N, C_i, Z_i, H, W); the last is the
  // occupancy descriptor.
  std::vector<torch::Tensor> forward(const torch::Tensor& bev, const CameraFeatures& cameras,
                                     const std::vector<torch::Tensor>& previous);
  // Times each stage ("voxel stage Z=z") into `times` (null: nothing timed).
  void setPartTimes(PartTimes* times) { times_ = times; }

 private:
  VoxelDecoderOptions options_;
  PartTimes* times_ = nullptr;
  std::vector<ColumnLift> lifts_;
  std::vector<VoxelPositionalEmbedding> positions_;
  std::vector<torch::nn::Linear> image_maps_;
  std::vector<std::vector<QueryLayer>> layers_;
};
TORCH_MODULE(VoxelDecoder);

// A grid of voxel queries through `layers` (the voxel stage of the decoder, and VoxelNet's
// encoder): queries (N, Z*H*W, C) over a Z x H x W volume spanning `range`; `levels` are the
// camera features already at C channels. Returns the volume (N, C, Z, H, W).
torch::Tensor runVoxelLayers(std::vector<QueryLayer>& layers, const torch::Tensor& queries, const GridShape& shape,
                             const GridRange& range, int64_t anchors, const CameraFeatures& cameras,
                             const std::vector<torch::Tensor>& levels, const torch::Tensor& previous);

}  // namespace occloop
