#include "perception/occnet/deformable_attention.hpp"

#include "perception/occnet/deformable_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace occloop {
namespace F = torch::nn::functional;

DeformableAttentionImpl::DeformableAttentionImpl(const DeformableAttentionOptions& options)
    : options_(options) {
  const auto& o = options_;
  if (o.embed_dims % o.heads != 0) {
    throw std::invalid_argument("deformable attention: embed_dims " + std::to_string(o.embed_dims) +
                                " is not a multiple of heads " + std::to_string(o.heads));
  }
  if (o.spatial_dims != 2 && o.spatial_dims != 3) {
    throw std::invalid_argument("deformable attention: spatial_dims must be 2 or 3");
  }
  const int64_t samples = o.heads * o.levels * o.points;
  sampling_offsets =
      register_module("sampling_offsets", torch::nn::Linear(o.embed_dims, samples * o.spatial_dims));
  attention_weights = register_module("attention_weights", torch::nn::Linear(o.embed_dims, samples));
  value_proj = register_module("value_proj", torch::nn::Linear(o.embed_dims, o.embed_dims));
  if (o.output_projection) {
    output_proj = register_module("output_proj", torch::nn::Linear(o.embed_dims, o.embed_dims));
  }
  initDeformableSampling(sampling_offsets, attention_weights, o.heads, o.levels, o.points);
}

void initDeformableSampling(torch::nn::Linear& sampling_offsets, torch::nn::Linear& attention_weights,
                            int64_t heads, int64_t groups, int64_t points) {
  // As the reference initialises them: offsets start at zero with a bias spreading the points
  // of each head outwards in its own direction (the same in every group), attention uniform.
  torch::NoGradGuard no_grad;
  const int64_t dims = sampling_offsets->bias.numel() / (heads * groups * points);
  torch::nn::init::zeros_(sampling_offsets->weight);
  auto bias = torch::zeros({heads, groups, points, dims});
  for (int64_t m = 0; m < heads; ++m) {
    const double angle = 2.0 * M_PI * static_cast<double>(m) / static_cast<double>(heads);
    for (int64_t g = 0; g < groups; ++g) {
      for (int64_t k = 0; k < points; ++k) {
        bias[m][g][k][0] = std::cos(angle) * static_cast<double>(k + 1);
        bias[m][g][k][1] = std::sin(angle) * static_cast<double>(k + 1);
      }
    }
  }
  sampling_offsets->bias.copy_(bias.flatten());
  torch::nn::init::zeros_(attention_weights->weight);
  torch::nn::init::zeros_(attention_weights->bias);
}

namespace {

// One level's values sampled at `locations` (N, Q, heads, K, D) in [0, 1]: (N * heads, hd, Q, K).
torch::Tensor sampleLevel(const torch::Tensor& head_values, const torch::Tensor& locations) {
  const int64_t n = locations.size(0), q = locations.size(1), heads = locations.size(2);
  const int64_t k = locations.size(3), d = locations.size(4);
  // grid_sample's grid in [-1, 1], one row per head: (N * heads, Q, K[, 1], D).
  auto grid = (2.0 * locations - 1.0).permute({0, 2, 1, 3, 4}).reshape({n * heads, q, k, d});
  if (d == 3) grid = grid.unsqueeze(3);
  auto sampled = F::grid_sample(
      head_values, grid,
      F::GridSampleFuncOptions().mode(torch::kBilinear).padding_mode(torch::kZeros).align_corners(false));
  return d == 3 ? sampled.squeeze(-1) : sampled;
}

}  // namespace

torch::Tensor DeformableAttentionImpl::forward(const torch::Tensor& query,
                                               const torch::Tensor& reference_points,
                                               const torch::Tensor& value) {
  return forward(query, reference_points, std::vector<torch::Tensor>{value});
}

namespace {

// Reference points per sampling point: (N, Q, 1, K, D); with G groups point k uses group k % G.
torch::Tensor pointReferences(const torch::Tensor& reference_points, int64_t n, int64_t q, int64_t points, int64_t d) {
  if (reference_points.dim() == 3) return reference_points.view({n, q, 1, 1, d});
  const int64_t groups = reference_points.size(2);
  if (points % groups != 0) {
    throw std::invalid_argument("deformable attention: " + std::to_string(points) + " points do not split into " +
                                std::to_string(groups) + " reference groups");
  }
  return reference_points.repeat({1, 1, points / groups, 1}).view({n, q, 1, points, d});
}

void checkLevelCount(const std::vector<torch::Tensor>& values, int64_t levels) {
  if (static_cast<int64_t>(values.size()) != levels) {
    throw std::invalid_argument("deformable attention: " + std::to_string(levels) + " value maps needed, " +
                                std::to_string(values.size()) + " given");
  }
}

void checkValue(const torch::Tensor& value, int64_t heads, int64_t d) {
  if (value.dim() != 2 + d || value.size(1) % heads != 0) {
    throw std::invalid_argument("deformable attention: a value map must be (N, C, " + std::string(d == 3 ? "Z, " : "") +
                                "H, W) with C a multiple of the heads");
  }
}

}  // namespace

torch::Tensor deformableSample(const std::vector<torch::Tensor>& values,
                               const torch::Tensor& reference_points, const torch::Tensor& offsets,
                               const torch::Tensor& weights) {
  const bool fused = offsets.device().is_cpu() && offsets.scalar_type() == torch::kFloat32 &&
                     std::all_of(values.begin(), values.end(), [](const torch::Tensor& v) {
                       return v.device().is_cpu() && v.scalar_type() == torch::kFloat32;
                     });
  return fused ? deformableSampleFused(values, reference_points, offsets, weights)
               : deformableSampleComposite(values, reference_points, offsets, weights);
}

torch::Tensor deformableSampleFused(const std::vector<torch::Tensor>& values, const torch::Tensor& reference_points,
                                    const torch::Tensor& offsets, const torch::Tensor& weights) {
  const int64_t n = offsets.size(0), q = offsets.size(1), heads = offsets.size(2), levels = offsets.size(3);
  const int64_t points = offsets.size(4), d = offsets.size(5);
  checkLevelCount(values, levels);
  std::vector<torch::Tensor> per_head;  // (N, heads, cells, head_dims)
  LevelShapes shapes;
  std::vector<float> scale;  // per level, the map's size in (x, y[, z]) order: offsets are in cells
  for (const auto& value : values) {
    checkValue(value, heads, d);
    const int64_t hd = value.size(1) / heads;
    per_head.push_back(value.reshape({n, heads, hd, -1}).transpose(2, 3).contiguous());
    shapes.push_back({value.size(-1), value.size(-2), d == 3 ? value.size(-3) : 1});
    for (int64_t a = 0; a < d; ++a) scale.push_back(static_cast<float>(shapes.back()[static_cast<std::size_t>(a)]));
  }
  const auto size = torch::tensor(scale, offsets.options()).view({1, 1, 1, levels, 1, d});
  const auto locations = pointReferences(reference_points, n, q, points, d).unsqueeze(3) + offsets / size;
  return fusedDeformableSample(per_head, shapes, locations, weights);
}

torch::Tensor deformableSampleComposite(const std::vector<torch::Tensor>& values,
                                        const torch::Tensor& reference_points, const torch::Tensor& offsets,
                                        const torch::Tensor& weights) {
  const int64_t n = offsets.size(0), q = offsets.size(1), heads = offsets.size(2), levels = offsets.size(3);
  const int64_t points = offsets.size(4), d = offsets.size(5);
  checkLevelCount(values, levels);
  const torch::Tensor ref = pointReferences(reference_points, n, q, points, d);
  // unbind, not select: its gradient is one stack, where each select's is a zero-filled copy of
  // the whole tensor.
  const auto level_offsets = offsets.unbind(3), level_weights = weights.unbind(3);
  torch::Tensor out;
  for (int64_t l = 0; l < levels; ++l) {
    const torch::Tensor& value = values[static_cast<std::size_t>(l)];
    checkValue(value, heads, d);
    const int64_t c = value.size(1), head_dims = c / heads;
    // Map sizes in the (x, y[, z]) order of the coordinates: W, H[, Z]; offsets are in cells.
    std::vector<float> size_xyz = {static_cast<float>(value.size(-1)), static_cast<float>(value.size(-2))};
    if (d == 3) size_xyz.push_back(static_cast<float>(value.size(-3)));
    const auto scale = torch::tensor(size_xyz, offsets.options());
    std::vector<int64_t> head_shape = {n * heads, head_dims};  // (N * heads, head_dims, [Z,] H, W)
    for (int64_t i = 2; i < value.dim(); ++i) head_shape.push_back(value.size(i));
    const auto locations = ref + level_offsets[l] / scale;                   // (N, Q, heads, K, D)
    const auto sampled = sampleLevel(value.reshape(head_shape), locations);  // (N * heads, hd, Q, K)
    const auto w = level_weights[l].permute({0, 2, 1, 3}).reshape({n * heads, 1, q, points});
    const auto level_out = (sampled * w).sum(-1);  // (N * heads, hd, Q)
    out = l == 0 ? level_out : out + level_out;
  }
  return out.view({n, -1, q}).transpose(1, 2);  // (N, Q, C)
}

torch::Tensor DeformableAttentionImpl::forward(const torch::Tensor& query,
                                               const torch::Tensor& reference_points,
                                               const std::vector<torch::Tensor>& values) {
  const auto& o = options_;
  const int64_t n = query.size(0), q = query.size(1), c = o.embed_dims, d = o.spatial_dims;
  if (static_cast<int64_t>(values.size()) != o.levels || reference_points.size(-1) != d) {
    throw std::invalid_argument("deformable attention: " + std::to_string(o.levels) +
                                " value maps and reference points (N, Q, [G,] " + std::to_string(d) +
                                ") needed");
  }
  std::vector<torch::Tensor> projected;
  for (const auto& value : values) {
    if (value.dim() != 2 + d || value.size(1) != c) {
      throw std::invalid_argument("deformable attention: a value map must be (N, " + std::to_string(c) +
                                  ", " + std::string(d == 3 ? "Z, " : "") + "H, W)");
    }
    std::vector<int64_t> shape = value.sizes().vec();
    projected.push_back(value_proj->forward(value.flatten(2).transpose(1, 2)).transpose(1, 2).reshape(shape));
  }
  const auto offsets = sampling_offsets->forward(query).view({n, q, o.heads, o.levels, o.points, d});
  const auto weights = attention_weights->forward(query)
                           .view({n, q, o.heads, o.levels * o.points})
                           .softmax(-1)
                           .view({n, q, o.heads, o.levels, o.points});
  const auto out = deformableSample(projected, reference_points, offsets, weights);
  return output_proj ? output_proj->forward(out) : out;
}

torch::Tensor alignToCurrentFrame(const torch::Tensor& features, const torch::Tensor& previous_from_current,
                                  const std::vector<double>& cell_size, const std::vector<double>& origin) {
  const int64_t d = features.dim() - 2;
  if ((d != 2 && d != 3) || static_cast<int64_t>(cell_size.size()) != d ||
      static_cast<int64_t>(origin.size()) != d) {
    throw std::invalid_argument(
        "alignToCurrentFrame: features (N, C, H, W) or (N, C, Z, H, W) with a cell size and "
        "origin per axis");
  }
  const auto opts = features.options().dtype(torch::kFloat32);
  // Cell centres of the current grid in metres, (x, y[, z]) per cell in the map's memory order.
  std::vector<torch::Tensor> axes;  // indexed x, y, z
  std::vector<int64_t> size_xyz = {features.size(-1), features.size(-2)};
  if (d == 3) size_xyz.push_back(features.size(-3));
  for (int64_t a = 0; a < d; ++a) {
    axes.push_back(torch::arange(size_xyz[a], opts).add(0.5).mul(cell_size[a]).add(origin[a]));
  }
  std::vector<torch::Tensor> mesh;  // meshgrid in memory order ([z,] y, x)
  if (d == 3) {
    mesh = torch::meshgrid({axes[2], axes[1], axes[0]}, "ij");
    std::swap(mesh[0], mesh[2]);  // now x, y, z
  } else {
    mesh = torch::meshgrid({axes[1], axes[0]}, "ij");
    std::swap(mesh[0], mesh[1]);  // now x, y
  }
  // Homogeneous points (x, y, z, 1); a BEV has z = 0.
  const auto zeros = torch::zeros_like(mesh[0]);
  const auto ones = torch::ones_like(mesh[0]);
  const auto points = torch::stack({mesh[0], mesh[1], d == 3 ? mesh[2] : zeros, ones}, -1);
  const auto moved = torch::matmul(points, previous_from_current.to(opts).transpose(0, 1));
  // Back to grid_sample's [-1, 1] coordinates of the previous grid.
  std::vector<torch::Tensor> normalized;
  for (int64_t a = 0; a < d; ++a) {
    const double extent = cell_size[a] * static_cast<double>(size_xyz[a]);
    normalized.push_back(moved.select(-1, a).sub(origin[a]).div(extent).mul(2.0).sub(1.0));
  }
  auto grid = torch::stack(normalized, -1).unsqueeze(0);  // (1, [Z,] H, W, D)
  std::vector<int64_t> batch = grid.sizes().vec();
  batch[0] = features.size(0);
  grid = grid.expand(batch);
  return F::grid_sample(
      features, grid,
      F::GridSampleFuncOptions().mode(torch::kBilinear).padding_mode(torch::kZeros).align_corners(false));
}

}  // namespace occloop
