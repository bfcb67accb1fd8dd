// The OccNet family end to end at tiny sizes: shapes through every kind, the temporal state, the
// voxel decoder's stages, gradients reaching every part, the config checks.

#include "perception/occnet/occnet_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace occloop {
namespace {

// Four cameras at the origin looking along +x, +y, -x and -y (f = W / 2: 90 degrees wide).
torch::Tensor ringCameras(int64_t h, int64_t w) {
  std::vector<torch::Tensor> cams;
  for (int i = 0; i < 4; ++i) {
    const double yaw = M_PI / 2.0 * i, c = std::cos(yaw), s = std::sin(yaw);
    auto cam_from_frame = torch::zeros({4, 4}, torch::kFloat64);
    // Depth along (c, s, 0), image right along (s, -c, 0), image down along -z.
    cam_from_frame[0][0] = s;
    cam_from_frame[0][1] = -c;
    cam_from_frame[1][2] = -1;
    cam_from_frame[2][0] = c;
    cam_from_frame[2][1] = s;
    cam_from_frame[3][3] = 1;
    auto k = torch::eye(4, torch::kFloat64);
    k[0][0] = k[1][1] = w / 2.0;
    k[0][2] = w / 2.0;
    k[1][2] = h / 2.0;
    cams.push_back(torch::matmul(k, cam_from_frame).to(torch::kFloat32));
  }
  return torch::stack(cams);
}

OccNetConfig tinyConfig(const std::string& kind) {
  OccNetConfig c;
  c.kind = kind;
  c.cameras = 4;
  c.backbone.depth = 18;
  c.backbone.base_width = 8;
  c.backbone.out_stages = {2, 3};
  c.fpn.channels = 16;
  c.fpn.levels = 2;
  c.grid.bev_h = 4;
  c.grid.bev_w = 6;
  c.grid.range = {-6.0, -4.0, -2.0, 6.0, 4.0, 2.0};
  c.grid.occupancy = {4, 8, 12};
  c.grid.segmentation = {8, 12};
  c.encoder.embed_dims = 16;
  c.encoder.heads = 2;
  c.encoder.temporal_points = 2;
  c.encoder.spatial_points = 4;
  c.encoder.anchors = 2;
  c.encoder.ffn_dims = 32;
  c.decoder.z = {2, 4};
  c.decoder.channels = {8, 4};
  c.lift.z = 4;
  c.lift.channels = 8;
  c.voxelnet_z = 2;
  c.heads.classes = 5;
  c.heads.hidden = 8;
  c.heads.flow = true;
  return c;
}

OccNetInput tinyInput(int64_t n, double x = 0.0) {
  OccNetInput in;
  in.images = torch::randn({n, 4, 3, 32, 48});
  in.img_from_frame = ringCameras(32, 48).unsqueeze(0).expand({n, -1, -1, -1}).contiguous();
  auto pose = torch::eye(4);
  pose[0][3] = x;
  in.world_from_frame = pose.unsqueeze(0).expand({n, -1, -1}).contiguous();
  return in;
}

class OccNetKinds : public ::testing::TestWithParam<std::string> {};

TEST_P(OccNetKinds, OutputsLandOnTheLabelGrids) {
  torch::manual_seed(3);
  OccNet model(tinyConfig(GetParam()));
  const auto out = model->forward(tinyInput(2));
  EXPECT_EQ(out.occupancy.sizes(), (std::vector<int64_t>{2, 5, 4, 8, 12}));
  EXPECT_EQ(out.flow.sizes(), (std::vector<int64_t>{2, 2, 4, 8, 12}));
  EXPECT_EQ(out.segmentation.sizes(), (std::vector<int64_t>{2, 4, 8, 12}));
  EXPECT_TRUE(torch::isfinite(out.occupancy).all().item<bool>());
  const auto labels = occupancyLabels(out.occupancy, 0.25);
  EXPECT_EQ(labels.sizes(), (std::vector<int64_t>{2, 4, 8, 12}));
  EXPECT_LE(labels.max().item<int64_t>(), 5);
  EXPECT_FALSE(out.state.empty());
}

// The previous frame's state changes the next frame's output (the temporal path is live), and
// an empty state gives what a scene's first frame gives.
TEST_P(OccNetKinds, ThePreviousFrameReachesTheNext) {
  torch::manual_seed(4);
  OccNet model(tinyConfig(GetParam()));
  {
    torch::NoGradGuard g;  // spread the temporal attention beyond its uniform start
    for (auto& p : model->named_parameters()) {
      if (p.key().find("temporal.attention_weights.weight") != std::string::npos) p.value().normal_(0.0, 0.5);
    }
  }
  torch::NoGradGuard g;
  const auto first = model->forward(tinyInput(1, 0.0));
  const auto second = tinyInput(1, 1.0);
  const auto with_history = model->forward(second, first.state);
  const auto without = model->forward(second);
  EXPECT_FALSE(torch::allclose(with_history.occupancy, without.occupancy));
  EXPECT_TRUE(torch::allclose(model->forward(second, OccNetState{}).occupancy, without.occupancy));
}

TEST_P(OccNetKinds, EveryPartGetsAGradient) {
  torch::manual_seed(5);
  OccNet model(tinyConfig(GetParam()));
  const auto out = model->forward(tinyInput(1));
  (out.occupancy.sum() + out.flow.sum() + out.segmentation.sum()).backward();
  for (const auto& p : model->named_parameters()) {
    ASSERT_TRUE(p.value().grad().defined()) << p.key();
    EXPECT_GT(p.value().grad().abs().sum().item<double>(), 0.0) << p.key();
  }
}

INSTANTIATE_TEST_SUITE_P(Kinds, OccNetKinds, ::testing::Values("occnet", "bevnet", "voxelnet"));

TEST(OccNetModel, TheDecoderRefinesStageByStage) {
  const auto c = tinyConfig("occnet");
  OccNet model(c);
  torch::NoGradGuard g;
  const auto out = model->forward(tinyInput(1));
  ASSERT_EQ(out.state.voxels.size(), 2u);
  EXPECT_EQ(out.state.voxels[0].sizes(), (std::vector<int64_t>{1, 8, 2, 4, 6}));
  EXPECT_EQ(out.state.voxels[1].sizes(), (std::vector<int64_t>{1, 4, 4, 4, 6}));
  EXPECT_EQ(out.state.bev.sizes(), (std::vector<int64_t>{1, 16, 4, 6}));
}

TEST(OccNetModel, TheOccupancyBiasStartsAtTheClassPrior) {
  auto c = tinyConfig("bevnet");
  c.heads.flow = false;
  OccNet model(c);
  torch::NoGradGuard g;
  const auto params = model->named_parameters();
  const auto bias = params["occupancy_head.mlp.7.bias"];
  EXPECT_NEAR(bias[0].item<double>(), std::log(0.01 / 0.99), 1e-6);
  EXPECT_FALSE(model->forward(tinyInput(1)).flow.defined());
}

TEST(OccNetModel, PartsAddUpToTheTotal) {
  OccNet model(tinyConfig("occnet"));
  const auto n = countParameters(model);
  EXPECT_EQ(n.backbone + n.neck + n.queries + n.encoder + n.decoder + n.heads, n.total);
  EXPECT_EQ(n.backbone, parameterCount(*model->backbone));
  EXPECT_EQ(n.queries, 4 * 6 * 16 + 4 * 8 + 6 * 8);  // BEV queries, row and column embeddings
  EXPECT_GT(n.decoder, 0);
}

TEST(OccNetModel, InconsistentConfigsAreRefusedByKey) {
  auto c = tinyConfig("occnet");
  c.decoder.channels = {8};
  EXPECT_THROW(
      {
        try {
          OccNet m(c);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("model.decoder"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  c = tinyConfig("occnet");
  c.grid.range[2] = 5.0;
  EXPECT_THROW(OccNet m(c), std::invalid_argument);
  c = tinyConfig("occnet");
  c.encoder.spatial_points = 3;
  EXPECT_THROW(OccNet m(c), std::invalid_argument);
  EXPECT_THROW(OccNet(tinyConfig("occnet"))->forward([] {
    auto in = tinyInput(1);
    in.images = in.images.narrow(1, 0, 3);
    return in;
  }()), std::invalid_argument);
}

}  // namespace
}  // namespace occloop
