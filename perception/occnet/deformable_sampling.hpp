#pragma once
// Multi-scale deformable sampling as one operator on the CPU, forward and backward: for each query
// and head the weighted sum over levels and points of the head's value channels sampled
// (bilinear in 2-D, trilinear in 3-D; grid_sample's align_corners = false and zero padding) at
// the given locations. The same numbers as sampling each level with grid_sample, weighting and
// summing (deformableSample's composite path), without materializing a (heads, channels, queries,
// points) tensor per level, and its gradient without their backward passes (on this project's
// 2-core machine the composite path's sampling and its gradient were a third of a training step).
//
// values: per level (N, heads, S_l, hd), contiguous, S_l the level's cells in (Z,) H, W order;
// locations: (N, Q, heads, levels, points, D) in [0, 1] (x, y[, z]), D = 2 or 3;
// weights: (N, Q, heads, levels, points). Returns (N, Q, heads * hd). Differentiable in all three.

#include <torch/torch.h>

#include <array>
#include <vector>

namespace occloop {

// The level sizes (W, H[, Z]) that `values` are laid out on, one entry per level.
using LevelShapes = std::vector<std::array<int64_t, 3>>;  // x, y, z (z = 1 in 2-D)

torch::Tensor fusedDeformableSample(const std::vector<torch::Tensor>& values, const LevelShapes& shapes,
                                    const torch::Tensor& locations, const torch::Tensor& weights);

}  // namespace occloop
