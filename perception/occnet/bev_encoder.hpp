#pragma once
// OccNet's BEV encoder in the BEVFormer style (reference.md section 3): layers of temporal
// self-attention, spatial cross-attention and a feed-forward block, each followed by LayerNorm.
//
// - TemporalSelfAttention: each BEV query attends, by 2-D deformable attention, to the previous
//   frame's BEV (aligned to the current frame by ego motion, alignToCurrentFrame) and to the
//   current queries; offsets and weights come from [previous BEV at the query, query] (2C wide)
//   and the two results are averaged, as BEVFormer's "BEV queue" of two. Without a previous BEV
//   (a scene's first frame) the current queries stand in for it.
// - SpatialCrossAttention: each BEV query's pillar points (pillarPoints, projectToCameras) are
//   its reference points in every camera; per camera the query samples that camera's FPN levels
//   (its points split over the pillar's anchors), and the results are averaged over the cameras
//   that see any of the pillar. A query no camera sees gets the output projection of zero.

#include <torch/torch.h>

#include <vector>

#include "perception/occnet/deformable_attention.hpp"

namespace occloop {

struct BevAttentionOptions {
  int64_t embed_dims = 256;
  int64_t heads = 8;
  int64_t points = 4;   // temporal: per query and BEV; spatial: per anchor
  int64_t levels = 4;   // FPN levels the spatial attention samples
  int64_t anchors = 4;  // pillar heights per BEV query
  int64_t ffn_dims = 512;
};

class TemporalSelfAttentionImpl : public torch::nn::Module {
 public:
  explicit TemporalSelfAttentionImpl(const BevAttentionOptions& options);
  // query (N, H*W, C); previous: aligned BEV (N, C, H, W) or undefined. Returns query + attention.
  torch::Tensor forward(const torch::Tensor& query, const torch::Tensor& previous, int64_t h, int64_t w);

  torch::nn::Linear sampling_offsets{nullptr}, attention_weights{nullptr}, value_proj{nullptr},
      output_proj{nullptr};

 private:
  BevAttentionOptions options_;
};
TORCH_MODULE(TemporalSelfAttention);

class SpatialCrossAttentionImpl : public torch::nn::Module {
 public:
  explicit SpatialCrossAttentionImpl(const BevAttentionOptions& options);
  // query (N, Q, C); features: per FPN level (N, cams, C, h_l, w_l); uv (cams, N, Q, anchors, 2) and
  // mask (cams, N, Q, anchors) from projectToCameras. Returns query + attention.
  torch::Tensor forward(const torch::Tensor& query, const std::vector<torch::Tensor>& features,
                        const torch::Tensor& uv, const torch::Tensor& mask);

 private:
  DeformableAttention attention_{nullptr};
  torch::nn::Linear output_proj{nullptr};
};
TORCH_MODULE(SpatialCrossAttention);

class BevEncoderLayerImpl : public torch::nn::Module {
 public:
  explicit BevEncoderLayerImpl(const BevAttentionOptions& options);
  torch::Tensor forward(const torch::Tensor& query, const torch::Tensor& previous, int64_t h, int64_t w,
                        const std::vector<torch::Tensor>& features, const torch::Tensor& uv,
                        const torch::Tensor& mask);

 private:
  TemporalSelfAttention temporal_{nullptr};
  SpatialCrossAttention spatial_{nullptr};
  torch::nn::Sequential ffn_{nullptr};
  torch::nn::LayerNorm norm1_{nullptr}, norm2_{nullptr}, norm3_{nullptr};
};
TORCH_MODULE(BevEncoderLayer);

// Reference points of an H x W BEV for the temporal attention: cell centres in [0, 1], (H*W, 2).
torch::Tensor bevReferencePoints(int64_t h, int64_t w);

}  // namespace occloop
