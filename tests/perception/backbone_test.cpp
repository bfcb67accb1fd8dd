// The image backbone and FPN: parameter counts equal to torchvision's ResNets (so ImageNet weights
// fit), strides and channels of the returned maps, and the FPN's levels.

#include "perception/occnet/backbone.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/test_support.hpp"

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

namespace occloop {
namespace {

// torchvision's names of a ResNet-18 state dict (conv1, bn1, layerS.B.convK / bnK, downsample),
// filled from another net of ours by the layout each name stands for.
torch::Dict<std::string, torch::Tensor> torchvisionState(ResNet& from) {
  torch::Dict<std::string, torch::Tensor> d;
  auto p = from->named_parameters();
  auto b = from->named_buffers();
  auto bn = [&](const std::string& tv, const std::string& own) {
    for (const char* x : {"weight", "bias"}) d.insert(tv + "." + x, p[own + "." + x].clone());
    for (const char* x : {"running_mean", "running_var", "num_batches_tracked"}) d.insert(tv + "." + x, b[own + "." + x].clone());
  };
  d.insert("conv1.weight", p["stem.0.weight"].clone());
  bn("bn1", "stem.1");
  for (int s = 1; s <= 4; ++s) {
    for (int k = 0; k < 2; ++k) {
      const std::string tv = "layer" + std::to_string(s) + "." + std::to_string(k), own = tv + ".body.";
      d.insert(tv + ".conv1.weight", p[own + "0.weight"].clone());
      bn(tv + ".bn1", own + "1");
      d.insert(tv + ".conv2.weight", p[own + "3.weight"].clone());
      bn(tv + ".bn2", own + "4");
      if (s > 1 && k == 0) {
        d.insert(tv + ".downsample.0.weight", p[tv + ".downsample.0.weight"].clone());
        bn(tv + ".downsample.1", tv + ".downsample.1");
      }
    }
  }
  d.insert("fc.weight", torch::randn({1000, 512}));
  d.insert("fc.bias", torch::randn({1000}));
  return d;
}

void save(const torch::Dict<std::string, torch::Tensor>& d, const std::filesystem::path& file) {
  const auto bytes = torch::pickle_save(torch::IValue(d));
  std::ofstream(file, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

TEST(Backbone, TorchvisionWeightsLoadByName) {
  testing::TempDir dir;
  BackboneOptions o;
  o.depth = 18;
  o.norm = "batch";
  torch::manual_seed(1);
  ResNet source(o);
  {
    torch::NoGradGuard g;  // statistics that differ from a fresh net's
    for (auto& buf : source->named_buffers()) {
      if (buf.key().find("running_mean") != std::string::npos) buf.value().normal_();
    }
  }
  torch::manual_seed(2);
  ResNet target(o);
  save(torchvisionState(source), dir / "r18.pt");
  // The trunk's 60 parameters and 3 statistics for each of its 20 BatchNorms; fc is skipped.
  EXPECT_EQ(loadTorchvisionResNet(*target, dir / "r18.pt"), 60 + 3 * 20);
  auto a = source->named_parameters(), b = target->named_parameters();
  for (const auto& p : a) EXPECT_TRUE(torch::equal(p.value(), b[p.key()])) << p.key();
  EXPECT_TRUE(torch::equal(source->named_buffers()["layer3.0.downsample.1.running_mean"],
                           target->named_buffers()["layer3.0.downsample.1.running_mean"]));
  const auto image = torch::randn({1, 3, 64, 64});
  source->eval(), target->eval();
  EXPECT_TRUE(torch::allclose(source->forward(image).back(), target->forward(image).back()));
  // A GroupNorm net takes the affine weights and leaves the statistics.
  o.norm = "group";
  ResNet grouped(o);
  EXPECT_EQ(loadTorchvisionResNet(*grouped, dir / "r18.pt"), 60);
}

TEST(Backbone, TorchvisionWeightsOfAnotherNetAreRefusedByKey) {
  testing::TempDir dir;
  BackboneOptions o;
  o.depth = 18;
  o.norm = "batch";
  ResNet net(o);
  auto state = torchvisionState(net);
  state.insert_or_assign("layer2.0.conv2.weight", torch::randn({128, 128, 1, 1}));
  save(state, dir / "bad.pt");
  OCCLOOP_EXPECT_THROW_WITH(loadTorchvisionResNet(*net, dir / "bad.pt"), std::runtime_error,
                            "layer2.0.conv2.weight has shape", "layer2.0.body.3.weight");
  state = torchvisionState(net);
  ASSERT_EQ(state.erase("layer4.1.bn2.weight"), 1u);
  save(state, dir / "short.pt");
  OCCLOOP_EXPECT_THROW_WITH(loadTorchvisionResNet(*net, dir / "short.pt"), std::runtime_error,
                            "has no weight for layer4.1.body.4.weight");
  std::ofstream(dir / "junk.pt") << "junk";
  OCCLOOP_EXPECT_THROW_WITH(loadTorchvisionResNet(*net, dir / "junk.pt"), std::runtime_error, "not a torch.save file");
  OCCLOOP_EXPECT_THROW_WITH(loadTorchvisionResNet(*net, dir / "absent.pt"), std::runtime_error, "cannot open");
}

}  // namespace
}  // namespace occloop
