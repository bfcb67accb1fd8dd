// The image backbone and FPN: parameter counts equal to torchvision's ResNets (so ImageNet weights
// fit), strides and channels of the returned maps, and the FPN's levels.

#include "perception/occnet/backbone.hpp"

#include <gtest/gtest.h>

namespace occloop {
namespace {

// torchvision's resnet50 / resnet101 have 25,557,032 / 44,549,160 parameters, of which the
// classifier (2048 x 1000 + 1000) is 2,049,000; the trunk here has no classifier.
TEST(Backbone, FullSizeResNetsHaveTorchvisionsParameterCounts) {
  BackboneOptions o;
  o.norm = "batch";
  o.depth = 50;
  EXPECT_EQ(parameterCount(*ResNet(o)), 25557032 - 2049000);
  o.depth = 101;
  o.norm = "group";  // GroupNorm has the same affine parameters as BatchNorm
  EXPECT_EQ(parameterCount(*ResNet(o)), 44549160 - 2049000);
  o.depth = 18;
  EXPECT_EQ(parameterCount(*ResNet(o)), 11689512 - (512 * 1000 + 1000));
}

TEST(Backbone, TinyResNetAndFpnGiveStridesAndChannels) {
  BackboneOptions o;
  o.depth = 18;
  o.base_width = 8;
  ResNet net(o);
  const auto maps = net->forward(torch::randn({2, 3, 64, 96}));
  ASSERT_EQ(maps.size(), 3u);
  EXPECT_EQ(maps[0].sizes(), (std::vector<int64_t>{2, 16, 8, 12}));  // stride 8
  EXPECT_EQ(maps[2].sizes(), (std::vector<int64_t>{2, 64, 2, 3}));   // stride 32
  EXPECT_EQ(net->outChannels(), (std::vector<int64_t>{16, 32, 64}));
  FpnOptions f;
  f.in_channels = net->outChannels();
  f.out_channels = 24;
  f.num_outs = 4;
  Fpn fpn(f);
  const auto levels = fpn->forward(maps);
  ASSERT_EQ(levels.size(), 4u);
  EXPECT_EQ(levels[0].sizes(), (std::vector<int64_t>{2, 24, 8, 12}));
  EXPECT_EQ(levels[3].sizes(), (std::vector<int64_t>{2, 24, 1, 2}));  // the extra stride-2 level
  o.depth = 42;
  EXPECT_THROW(ResNet{o}, std::invalid_argument);
}

}  // namespace
}  // namespace occloop
