// The BEV encoder's attentions: what the previous BEV and each camera contribute, and to which
// queries.

#include "perception/occnet/bev_encoder.hpp"

#include <gtest/gtest.h>

namespace occloop {
namespace {

AttentionLayerOptions small() {
  AttentionLayerOptions o;
  o.embed_dims = 16;
  o.heads = 2;
  o.temporal_points = 2;
  o.spatial_points = 4;
  o.levels = 2;
  o.anchors = 2;
  o.ffn_dims = 32;
  return o;
}

TEST(BevEncoder, TemporalAttentionWithoutAPreviousBevUsesTheCurrentOne) {
  torch::manual_seed(1);
  TemporalSelfAttention tsa(small());
  {
    torch::NoGradGuard g;
    tsa->sampling_offsets->weight.normal_(0.0, 0.3);
    tsa->attention_weights->weight.normal_(0.0, 0.3);
  }
  const int64_t h = 3, w = 4;
  const auto query = torch::randn({2, h * w, 16});
  const auto first = tsa->forward(query, torch::Tensor(), {h, w});
  ASSERT_EQ(first.sizes(), (std::vector<int64_t>{2, h * w, 16}));
  const auto as_map = query.transpose(1, 2).reshape({2, 16, h, w});
  EXPECT_TRUE(torch::allclose(first, tsa->forward(query, as_map, {h, w})));
  EXPECT_FALSE(torch::allclose(first, tsa->forward(query, torch::randn({2, 16, h, w}), {h, w})));
  EXPECT_EQ(gridReferencePoints({2, 4})[5][0].item<float>(), 0.375f);  // row 1, column 1: x = 1.5 / 4
}

// Two cameras: query 0 seen by camera 0 only, query 1 by both, query 2 by none. Camera 1's
// features reach query 1 only; an unseen query gets the output projection of zero.
TEST(BevEncoder, SpatialAttentionAveragesTheCamerasThatSeeAQuery) {
  torch::manual_seed(2);
  SpatialCrossAttention sca(small());
  const int64_t n = 1, q = 3, cams = 2, anchors = 2;
  const auto query = torch::randn({n, q, 16});
  std::vector<torch::Tensor> features = {torch::randn({n, cams, 16, 6, 8}),
                                         torch::randn({n, cams, 16, 3, 4})};
  const auto uv = torch::rand({cams, n, q, anchors, 2});
  auto mask = torch::zeros({cams, n, q, anchors}, torch::kBool);
  mask[0][0][0][1] = true;
  mask[0][0][1][0] = true;
  mask[1][0][1][1] = true;
  const auto out = sca->forward(query, features, uv, mask);
  ASSERT_EQ(out.sizes(), (std::vector<int64_t>{n, q, 16}));
  auto changed = features;
  changed[0] = features[0].clone();
  changed[0].select(1, 1).normal_();
  changed[1] = features[1].clone();
  changed[1].select(1, 1).normal_();
  const auto again = sca->forward(query, changed, uv, mask);
  EXPECT_TRUE(torch::allclose(out[0][0], again[0][0]));   // camera 1 does not see query 0
  EXPECT_FALSE(torch::allclose(out[0][1], again[0][1]));  // it sees query 1
  EXPECT_TRUE(torch::allclose(out[0][2], again[0][2]));
  const auto& bias = sca->named_parameters()["output_proj.bias"];
  EXPECT_TRUE(torch::allclose(out[0][2], query[0][2] + bias));
}

TEST(BevEncoder, ALayerKeepsTheQueriesShape) {
  QueryLayer layer(small());
  const int64_t h = 2, w = 3, cams = 2;
  std::vector<torch::Tensor> features = {torch::randn({1, cams, 16, 6, 8}),
                                         torch::randn({1, cams, 16, 3, 4})};
  const auto out =
      layer->forward(torch::randn({1, h * w, 16}), torch::Tensor(), {h, w}, features,
                     torch::rand({cams, 1, h * w, 2, 2}), torch::ones({cams, 1, h * w, 2}, torch::kBool));
  EXPECT_EQ(out.sizes(), (std::vector<int64_t>{1, h * w, 16}));
}

// Images padded from 450 to 480 rows (a multiple of stride 32): a point at the image centre lies
// at 225 / 480 of the padded map the features span, and the padding itself is not "seen".
TEST(BevEncoder, ProjectionsLandOnThePaddedFeatureMaps) {
  auto cam = torch::zeros({4, 4});
  cam[0][1] = -1, cam[1][2] = -1, cam[2][0] = 1, cam[3][3] = 1;  // looking along +x
  auto k = torch::eye(4);
  k[0][0] = k[1][1] = 400, k[0][2] = 400, k[1][2] = 225;
  CameraFeatures cameras;
  cameras.img_from_frame = torch::matmul(k, cam).view({1, 1, 4, 4});
  cameras.image_hw = {450, 800};
  cameras.padded_hw = {480, 800};
  // Ahead at the centre; and 10 m ahead, 5.85 m down: v = 225 + 400 * 0.585 = 459 px, in the padding.
  const auto points = torch::tensor({10.0f, 0.0f, 0.0f, 10.0f, 0.0f, -5.85f}).view({1, 2, 1, 3});
  const CameraHits hits = projectIntoFeatures(points, cameras);
  EXPECT_NEAR(hits.uv[0][0][0][0][1].item<float>(), 225.0f / 480.0f, 1e-6);
  EXPECT_NEAR(hits.uv[0][0][0][0][0].item<float>(), 0.5f, 1e-6);
  EXPECT_TRUE(hits.mask[0][0][0][0].item<bool>());
  EXPECT_FALSE(hits.mask[0][0][1][0].item<bool>());
}

}  // namespace
}  // namespace occloop
