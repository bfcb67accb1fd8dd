#pragma once
// Multi-head deformable attention over a 2-D (BEV, image) or 3-D (voxel) feature map, the
// attention of BEVFormer's encoder and OccNet's voxel decoder (reference.md section 3):
//
//   DA(q, p, {V_l}) = sum_m W_m sum_l sum_k A_mlk W'_m V_l(p + dp_mlk)
//
// for a query q with reference point p: per head m, level l (one map, or FPN levels) and point k,
// the sampling offsets dp_mlk and weights A_mlk (softmax over the L x K points of a head) are
// linear in q; V_l is sampled bilinearly (2-D) or trilinearly (3-D) at p + dp_mlk with zeros
// outside (torch::grid_sample, so the same code runs on CPU and CUDA).
// W'_m is the value projection of head m, W_m the output projection.
//
// Coordinates: a reference point is normalized to [0, 1] per axis, in the map's (x, y[, z])
// order, the centre of cell i of n at (i + 0.5) / n (grid_sample with align_corners = false).
// Offsets are in cells: the sampling location is p + dp / (W, H[, Z]).

#include <torch/torch.h>

#include <vector>

namespace occloop {

struct DeformableAttentionOptions {
  int64_t embed_dims = 256;
  int64_t heads = 8;
  int64_t points = 4;
  int64_t spatial_dims = 3;       // 2: value (N, C, H, W); 3: value (N, C, Z, H, W)
  int64_t levels = 1;             // maps of one query (FPN levels): K points on each, softmax over all
  bool output_projection = true;  // false: the heads' concatenation, for a caller with its own
};

class DeformableAttentionImpl : public torch::nn::Module {
 public:
  explicit DeformableAttentionImpl(const DeformableAttentionOptions& options);

  // query (N, Q, C), reference_points (N, Q, D) in [0, 1], value (N, C, [Z,] H, W) -> (N, Q, C).
  torch::Tensor forward(const torch::Tensor& query, const torch::Tensor& reference_points,
                        const torch::Tensor& value);
  // The same over `levels` maps of any sizes (the reference point is shared, normalized per map).
  // Reference points may also come in G groups, (N, Q, G, D): point k starts from group k % G
  // (BEVFormer's pillar anchors: the points of a query split over its anchors).
  torch::Tensor forward(const torch::Tensor& query, const torch::Tensor& reference_points,
                        const std::vector<torch::Tensor>& values);

  const DeformableAttentionOptions& options() const { return options_; }
  torch::nn::Linear sampling_offsets{nullptr}, attention_weights{nullptr}, value_proj{nullptr},
      output_proj{nullptr};

 private:
  DeformableAttentionOptions options_;
};
TORCH_MODULE(DeformableAttention);

// The reference's initialisation of a deformable attention's offsets (zero weights, a bias that
// sends the K points of head m, in each of `groups` (levels, or BEVFormer's queue), 1..K cells out
// along the angle 2 pi m / heads) and attention weights (uniform). The offsets' output layout is
// (heads, groups, points, dims).
void initDeformableSampling(torch::nn::Linear& sampling_offsets, torch::nn::Linear& attention_weights,
                            int64_t heads, int64_t groups, int64_t points);

// The sampling at the core of DeformableAttention, for modules that make their own offsets and
// weights (temporal self-attention): `values` one per level, already projected, (N, C, [Z,] H, W);
// `reference_points` (N, Q, D) or (N, Q, G, D); `offsets` (N, Q, heads, levels, K, D) in cells;
// `weights` (N, Q, heads, levels, K), normalized. Returns (N, Q, C), the heads concatenated.
// float32 on the CPU: the fused operator (deformable_sampling.hpp); elsewhere the composite of
// grid_sample per level, weighting and sum. The two agree to float rounding.
torch::Tensor deformableSample(const std::vector<torch::Tensor>& values,
                               const torch::Tensor& reference_points, const torch::Tensor& offsets,
                               const torch::Tensor& weights);
torch::Tensor deformableSampleFused(const std::vector<torch::Tensor>& values, const torch::Tensor& reference_points,
                                    const torch::Tensor& offsets, const torch::Tensor& weights);
torch::Tensor deformableSampleComposite(const std::vector<torch::Tensor>& values,
                                        const torch::Tensor& reference_points, const torch::Tensor& offsets,
                                        const torch::Tensor& weights);

// The features of the previous frame in the current frame's cells: each current cell centre is
// moved by `previous_from_current` (a 4 x 4 rigid transform, metres) into the previous frame and
// the previous features sampled there (zeros where it falls outside). `features` is (N, C, H, W)
// (a BEV: x along W, y along H) or (N, C, Z, H, W) (a voxel grid); `cell_size` and `origin` (the
// minimum corner, metres) give the grid's metric extent per axis (x, y[, z]).
torch::Tensor alignToCurrentFrame(const torch::Tensor& features, const torch::Tensor& previous_from_current,
                                  const std::vector<double>& cell_size, const std::vector<double>& origin);

}  // namespace occloop
