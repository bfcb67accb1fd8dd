#pragma once
// OccNet's BEV encoder in the BEVFormer style (reference.md section 3), and the query layer it
// shares with the voxel decoder: temporal self-attention, spatial cross-attention and a
// feed-forward block, each followed by LayerNorm, over a grid of queries that is a BEV (2-D) or a
// voxel volume (3-D).
//
// - TemporalSelfAttention: each query attends, by deformable attention, to the previous frame's
//   features (aligned to the current frame by ego motion, alignToCurrentFrame) and to the current
//   queries; offsets and weights come from [previous features at the query, query] (2C wide) and
//   the two results are averaged, as BEVFormer's "BEV queue" of two. Without previous features
//   (a scene's first frame) the current queries stand in for them.
// - SpatialCrossAttention: each query's 3-D reference points (pillarPoints, voxelPoints,
//   projectToCameras) are its reference points in every camera; per camera, only the queries that
//   camera sees (BEVFormer's "rebatch") sample that camera's FPN levels (their points split over
//   the query's anchors, point k from anchor k % anchors), and the results are averaged over the cameras that see any of its
//   anchors. A query no camera sees gets the output projection of zero.
// - BevEncoder: learned BEV queries plus a learned row/column positional embedding (added once),
//   `layers` query layers, pillars of `anchors` heights spread over the z range by BEVFormer's rule
//   (linspace(0.5, Z - 0.5) of a Z-metre range).

#include <torch/torch.h>

#include <array>
#include <vector>

#include "perception/occnet/camera_projection.hpp"
#include "perception/occnet/deformable_attention.hpp"

namespace occloop {

struct AttentionLayerOptions {
  int64_t embed_dims = 256;
  int64_t heads = 8;
  int64_t temporal_points = 4;  // per head, query and map (previous, current)
  int64_t spatial_points = 8;   // per head, query and FPN level, split over the anchors
  int64_t levels = 4;           // FPN levels the spatial attention samples
  int64_t anchors = 4;          // reference points of a query in the cameras (pillar heights, points in a voxel)
  int64_t ffn_dims = 512;
  int64_t spatial_dims = 2;  // 2: a BEV of queries (H, W); 3: a voxel volume (Z, H, W)
};

// A grid of queries in memory order: {H, W} or {Z, H, W}; queries are flattened in that order.
using GridShape = std::vector<int64_t>;

class TemporalSelfAttentionImpl : public torch::nn::Module {
 public:
  explicit TemporalSelfAttentionImpl(const AttentionLayerOptions& options);
  // query (N, Q, C) over `shape`; previous: the aligned previous features (N, C, [Z,] H, W) or
  // undefined. Returns query + attention.
  torch::Tensor forward(const torch::Tensor& query, const torch::Tensor& previous, const GridShape& shape);

  torch::nn::Linear sampling_offsets{nullptr}, attention_weights{nullptr}, value_proj{nullptr},
      output_proj{nullptr};

 private:
  AttentionLayerOptions options_;
};
TORCH_MODULE(TemporalSelfAttention);

class SpatialCrossAttentionImpl : public torch::nn::Module {
 public:
  explicit SpatialCrossAttentionImpl(const AttentionLayerOptions& options);
  // query (N, Q, C); features: per FPN level (N, cams, C, h_l, w_l); uv (cams, N, Q, anchors, 2) and
  // mask (cams, N, Q, anchors) from projectToCameras. Returns query + attention.
  torch::Tensor forward(const torch::Tensor& query, const std::vector<torch::Tensor>& features,
                        const torch::Tensor& uv, const torch::Tensor& mask);

 private:
  DeformableAttention attention_{nullptr};
  torch::nn::Linear output_proj{nullptr};
};
TORCH_MODULE(SpatialCrossAttention);

class QueryLayerImpl : public torch::nn::Module {
 public:
  explicit QueryLayerImpl(const AttentionLayerOptions& options);
  torch::Tensor forward(const torch::Tensor& query, const torch::Tensor& previous, const GridShape& shape,
                        const std::vector<torch::Tensor>& features, const torch::Tensor& uv,
                        const torch::Tensor& mask);

 private:
  TemporalSelfAttention temporal_{nullptr};
  SpatialCrossAttention spatial_{nullptr};
  torch::nn::Sequential ffn_{nullptr};
  torch::nn::LayerNorm norm1_{nullptr}, norm2_{nullptr}, norm3_{nullptr};
};
TORCH_MODULE(QueryLayer);

// Reference points of a grid of queries: cell centres normalized to [0, 1], (prod(shape), D) in
// the (x, y[, z]) order of deformable attention.
torch::Tensor gridReferencePoints(const GridShape& shape);

// The metric extent of the grids: {x_min, y_min, z_min, x_max, y_max, z_max} (metres, the frame
// of the occupancy: OpenOcc's LiDAR frame, the synthetic set's ego frame).
using GridRange = std::array<double, 6>;

// What the encoders see of the cameras: per FPN level (N, cams, C, h_l, w_l), the projections
// (N, cams, 4, 4) from the grid's frame to the pixels of images of `image_hw`. The images were
// padded (right and bottom) to `padded_hw`, a multiple of every level's stride, so each level's
// map covers exactly the padded image.
struct CameraFeatures {
  std::vector<torch::Tensor> levels;
  torch::Tensor img_from_frame;
  std::array<int64_t, 2> image_hw{0, 0};
  std::array<int64_t, 2> padded_hw{0, 0};
};

// Reference points (N, Q, D, 3) in the cameras: seen where they fall inside the image (not its
// padding), uv normalized to the padded image that the feature maps span.
CameraHits projectIntoFeatures(const torch::Tensor& points, const CameraFeatures& cameras);

struct BevEncoderOptions {
  AttentionLayerOptions layer;  // spatial_dims 2
  int64_t layers = 6;
  int64_t bev_h = 200;
  int64_t bev_w = 200;
  GridRange range{-50.0, -50.0, -5.0, 50.0, 50.0, 3.0};
};

class BevEncoderImpl : public torch::nn::Module {
 public:
  explicit BevEncoderImpl(const BevEncoderOptions& options);
  // The BEV (N, C, H, W) of a frame; `previous` is the previous frame's BEV already aligned to
  // this frame (alignToCurrentFrame), or undefined for a scene's first frame.
  torch::Tensor forward(const CameraFeatures& cameras, const torch::Tensor& previous);
  // The pillar heights (metres) of the spatial cross-attention.
  std::vector<double> pillarHeights() const;

 private:
  BevEncoderOptions options_;
  torch::nn::Embedding queries_{nullptr}, row_embed_{nullptr}, col_embed_{nullptr};
  std::vector<QueryLayer> layers_;
};
TORCH_MODULE(BevEncoder);

// The learned positional embedding of BEVFormer: a row and a column embedding of C/2 each,
// concatenated per cell, (H * W, C).
torch::Tensor learnedPositionalEmbedding(const torch::nn::Embedding& rows, const torch::nn::Embedding& cols);

}  // namespace occloop
