// Deformable attention against a direct evaluation of its formula, and the ego-motion alignment
// of a previous frame's features.

#include "perception/occnet/deformable_attention.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace occloop {
namespace {

// Trilinear interpolation of one channel at a location in cell units (cell i's centre at i + 0.5),
// zero outside: grid_sample's align_corners = false with zero padding, written out.
double trilinear(const torch::Tensor& v, double x, double y, double z) {  // v: (Z, H, W)
  const double gx = x - 0.5, gy = y - 0.5, gz = z - 0.5;
  const int x0 = static_cast<int>(std::floor(gx)), y0 = static_cast<int>(std::floor(gy)),
            z0 = static_cast<int>(std::floor(gz));
  double out = 0.0;
  for (int dz = 0; dz < 2; ++dz) {
    for (int dy = 0; dy < 2; ++dy) {
      for (int dx = 0; dx < 2; ++dx) {
        const int xi = x0 + dx, yi = y0 + dy, zi = z0 + dz;
        if (xi < 0 || yi < 0 || zi < 0 || xi >= v.size(2) || yi >= v.size(1) || zi >= v.size(0)) continue;
        const double w =
            (dx ? gx - x0 : 1 - (gx - x0)) * (dy ? gy - y0 : 1 - (gy - y0)) * (dz ? gz - z0 : 1 - (gz - z0));
        out += w * v[zi][yi][xi].item<double>();
      }
    }
  }
  return out;
}

// DA(q, p, {V_l}) = W_out( concat_m sum_l sum_k softmax_lk(A q)_mlk * (W' V_l)_m(p + dp_mlk) ),
// evaluated voxel by voxel with the module's own weights (random offsets and attention), on two
// maps of different sizes.
TEST(DeformableAttention, ThreeDimensionalEqualsItsFormula) {
  torch::manual_seed(3);
  DeformableAttentionOptions o;
  o.embed_dims = 8;
  o.heads = 2;
  o.points = 3;
  o.spatial_dims = 3;
  o.levels = 2;
  DeformableAttention da(o);
  {
    torch::NoGradGuard g;  // non-trivial offsets and attention, not the initial ones
    da->sampling_offsets->weight.normal_(0.0, 0.5);
    da->attention_weights->weight.normal_(0.0, 0.5);
  }
  const int64_t Q = 4;
  const std::vector<std::array<int64_t, 3>> sizes = {{3, 4, 5}, {2, 2, 3}};  // (Z, H, W) per level
  std::vector<torch::Tensor> values;
  for (const auto& zhw : sizes) values.push_back(torch::randn({1, o.embed_dims, zhw[0], zhw[1], zhw[2]}));
  const auto query = torch::randn({1, Q, o.embed_dims});
  const auto ref = torch::rand({1, Q, 3});
  const auto out = da->forward(query, ref, values);
  ASSERT_EQ(out.sizes(), (std::vector<int64_t>{1, Q, o.embed_dims}));

  torch::NoGradGuard g;
  const int64_t hd = o.embed_dims / o.heads;
  std::vector<torch::Tensor> projected;
  for (std::size_t l = 0; l < values.size(); ++l) {
    const auto& zhw = sizes[l];
    projected.push_back(da->value_proj->forward(values[l].flatten(2).transpose(1, 2))
                            .transpose(1, 2)
                            .reshape({o.embed_dims, zhw[0], zhw[1], zhw[2]}));
  }
  const auto offsets = da->sampling_offsets->forward(query).view({Q, o.heads, o.levels, o.points, 3});
  const auto attn = da->attention_weights->forward(query)
                        .view({Q, o.heads, o.levels * o.points})
                        .softmax(-1)
                        .view({Q, o.heads, o.levels, o.points});
  for (int64_t qi = 0; qi < Q; ++qi) {
    std::vector<float> heads_out(o.embed_dims, 0.0f);
    for (int64_t m = 0; m < o.heads; ++m) {
      for (int64_t l = 0; l < o.levels; ++l) {
        const auto& zhw = sizes[static_cast<std::size_t>(l)];
        for (int64_t k = 0; k < o.points; ++k) {
          // In cells: p * size + dp.
          const double x = ref[0][qi][0].item<double>() * zhw[2] + offsets[qi][m][l][k][0].item<double>();
          const double y = ref[0][qi][1].item<double>() * zhw[1] + offsets[qi][m][l][k][1].item<double>();
          const double z = ref[0][qi][2].item<double>() * zhw[0] + offsets[qi][m][l][k][2].item<double>();
          const double a = attn[qi][m][l][k].item<double>();
          for (int64_t c = 0; c < hd; ++c) {
            heads_out[m * hd + c] +=
                a * trilinear(projected[static_cast<std::size_t>(l)][m * hd + c], x, y, z);
          }
        }
      }
    }
    const auto expected = da->output_proj->forward(torch::tensor(heads_out).view({1, o.embed_dims}));
    EXPECT_TRUE(torch::allclose(out[0][qi], expected[0], 1e-4, 1e-5)) << "query " << qi;
  }
}

TEST(DeformableAttention, TwoDimensionalShapesAndTheInitialSpread) {
  DeformableAttentionOptions o;
  o.embed_dims = 16;
  o.heads = 4;
  o.points = 2;
  o.spatial_dims = 2;
  DeformableAttention da(o);
  const auto out = da->forward(torch::randn({2, 7, 16}), torch::rand({2, 7, 2}), torch::randn({2, 16, 6, 9}));
  EXPECT_EQ(out.sizes(), (std::vector<int64_t>{2, 7, 16}));
  // The initial offsets of head 0 point along +x, 1 and 2 cells out.
  const auto b = da->sampling_offsets->bias.view({4, 2, 2});
  EXPECT_FLOAT_EQ(b[0][1][0].item<float>(), 2.0f);
  EXPECT_NEAR(b[0][1][1].item<float>(), 0.0f, 1e-6);
  EXPECT_THROW(DeformableAttention(DeformableAttentionOptions{10, 4, 2, 2, 1}), std::invalid_argument);
}

// A previous frame 2 cells (1 m at 0.5 m) behind: the ego moved +1 m in x, so what the previous
// frame had at cell x + 2 is at cell x now; the voxel variant moves by whole cells in z too.
TEST(AlignToCurrentFrame, MovesFeaturesByTheEgoMotionInCells) {
  auto bev = torch::zeros({1, 1, 4, 8});
  bev[0][0][1][5] = 1.0;
  auto previous_from_current = torch::eye(4);
  previous_from_current[0][3] = 1.0;  // a current point lies 1 m further along x in the previous frame
  const auto aligned = alignToCurrentFrame(bev, previous_from_current, {0.5, 0.5}, {-2.0, -1.0});
  EXPECT_FLOAT_EQ(aligned[0][0][1][3].item<float>(), 1.0f);
  EXPECT_FLOAT_EQ(aligned.sum().item<float>(), 1.0f);
  auto vox = torch::zeros({1, 2, 3, 4, 8});
  vox[0][1][2][1][5] = 4.0;
  previous_from_current[2][3] = 0.5;  // and one 0.5 m cell up
  const auto v = alignToCurrentFrame(vox, previous_from_current, {0.5, 0.5, 0.5}, {-2.0, -1.0, 0.0});
  EXPECT_FLOAT_EQ(v[0][1][1][1][3].item<float>(), 4.0f);
  EXPECT_FLOAT_EQ(v.sum().item<float>(), 4.0f);
  // A 90-degree turn about the grid's centre maps the +x neighbour of the centre to +y.
  auto turn = torch::zeros({1, 1, 4, 4});
  turn[0][0][1][2] = 1.0;  // cell centre (x, y) = (0.25, -0.25) on a grid [-1, 1]^2 of 0.5 m
  auto rot = torch::eye(4);
  rot[0][0] = 0.0;
  rot[0][1] = 1.0;  // previous = R * current with R a -90 degree turn: x_prev = y_cur, y_prev = -x_cur
  rot[1][0] = -1.0;
  rot[1][1] = 0.0;
  const auto t = alignToCurrentFrame(turn, rot, {0.5, 0.5}, {-1.0, -1.0});
  // Current (x, y) = (0.25, 0.25) goes to previous (0.25, -0.25): row 2 (y), column 2 (x).
  EXPECT_FLOAT_EQ(t[0][0][2][2].item<float>(), 1.0f);
  EXPECT_FLOAT_EQ(t.sum().item<float>(), 1.0f);
}

// The fused CPU operator against the composite of grid_sample, weighting and sum, in 2-D (two
// levels of different sizes, grouped reference points) and 3-D, with points pushed off the maps
// (zero padding): the same outputs and the same gradients of the values, reference points,
// offsets and weights.
TEST(DeformableAttention, TheFusedSamplingEqualsTheCompositeAndItsGradients) {
  torch::manual_seed(3);
  struct Case {
    std::vector<std::vector<int64_t>> maps;  // value map shapes (N, C, [Z,] H, W)
    int64_t d, groups;
  };
  for (const Case& c : {Case{{{2, 8, 5, 7}, {2, 8, 3, 4}}, 2, 2}, Case{{{1, 8, 3, 4, 6}}, 3, 1}}) {
    const int64_t n = c.maps[0][0], q = 9, heads = 2, levels = static_cast<int64_t>(c.maps.size()), points = 4;
    std::vector<torch::Tensor> values;
    for (const auto& shape : c.maps) values.push_back(torch::randn(shape).requires_grad_(true));
    const auto ref = (c.groups > 1 ? torch::rand({n, q, c.groups, c.d}) : torch::rand({n, q, c.d})).requires_grad_(true);
    const auto offsets = (torch::randn({n, q, heads, levels, points, c.d}) * 2.5).requires_grad_(true);
    const auto weights = torch::rand({n, q, heads, levels, points}).requires_grad_(true);
    const auto probe = torch::randn({n, q, 8});
    std::vector<torch::Tensor> outs, grads;
    for (const bool fused : {true, false}) {
      const auto out = fused ? deformableSampleFused(values, ref, offsets, weights)
                             : deformableSampleComposite(values, ref, offsets, weights);
      std::vector<torch::Tensor> inputs = values;
      inputs.insert(inputs.end(), {ref, offsets, weights});
      const auto g = torch::autograd::grad({(out * probe).sum()}, inputs);
      outs.push_back(out);
      grads.push_back(torch::cat([&] {
        std::vector<torch::Tensor> flat;
        for (const auto& t : g) flat.push_back(t.flatten());
        return flat;
      }()));
    }
    EXPECT_TRUE(torch::allclose(outs[0], outs[1], 1e-5, 1e-5)) << (outs[0] - outs[1]).abs().max().item<double>();
    EXPECT_TRUE(torch::allclose(grads[0], grads[1], 1e-4, 1e-4)) << (grads[0] - grads[1]).abs().max().item<double>();
    EXPECT_GT(grads[0].abs().sum().item<double>(), 1.0);
  }
}

}  // namespace
}  // namespace occloop
