// The OccNet family end to end at tiny sizes: shapes through every kind, the temporal state, the
// voxel decoder's stages, gradients reaching every part, the config checks.

#include "perception/occnet/occnet_model.hpp"
#include "tests/perception/occnet_test_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace occloop {
namespace {
using testing_occnet::ringCameras;
using testing_occnet::tinyConfig;
using testing_occnet::tinyInput;

class OccNetKinds : public ::testing::TestWithParam<std::string> {};

TEST_P(OccNetKinds, OutputsLandOnTheLabelGrids) {
  torch::manual_seed(3);
  OccNet model(tinyConfig(GetParam()));
  const auto out = model->forward(tinyInput(2));
  EXPECT_EQ(out.occupancy.sizes(), (std::vector<int64_t>{2, 5, 4, 8, 12}));
  EXPECT_EQ(out.flow.sizes(), (std::vector<int64_t>{2, 2, 4, 8, 12}));
  EXPECT_EQ(out.segmentation.sizes(), (std::vector<int64_t>{2, 4, 8, 12}));
  ASSERT_EQ(out.detection.logits.size(), 2u);  // one per decoder layer of the detection head
  EXPECT_EQ(out.detection.logits.back().sizes(), (std::vector<int64_t>{2, 6, 10}));
  EXPECT_EQ(out.detection.codes.back().sizes(), (std::vector<int64_t>{2, 6, 10}));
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
  auto total = out.occupancy.sum() + out.flow.sum() + out.segmentation.sum();
  for (std::size_t l = 0; l < out.detection.logits.size(); ++l) {
    total = total + out.detection.logits[l].sum() + out.detection.codes[l].sum();
  }
  total.backward();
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
