#include "perception/occnet/backbone.hpp"

#include <fstream>
#include <map>
#include <regex>
#include <stdexcept>

#include "core/formats/file_io.hpp"

namespace occloop {
namespace nn = torch::nn;

namespace {

nn::AnyModule norm2d(const std::string& kind, int64_t channels) {
  if (kind == "batch") return nn::AnyModule(nn::BatchNorm2d(channels));
  if (kind == "group")
    return nn::AnyModule(nn::GroupNorm(nn::GroupNormOptions(std::min<int64_t>(32, channels), channels)));
  throw std::invalid_argument("backbone: norm '" + kind + "' is not one of: batch, group");
}

nn::Conv2d conv(int64_t in, int64_t out, int64_t k, int64_t stride) {
  return nn::Conv2d(nn::Conv2dOptions(in, out, k).stride(stride).padding(k / 2).bias(false));
}

// A residual block: basic (two 3 x 3) or bottleneck (1 x 1, 3 x 3 with the stride, 1 x 1 to x4).
class BlockImpl : public nn::Module {
 public:
  BlockImpl(bool bottleneck, int64_t in, int64_t width, int64_t stride, const std::string& norm) {
    const int64_t out = bottleneck ? width * 4 : width;
    if (bottleneck) {
      body = nn::Sequential(conv(in, width, 1, 1), norm2d(norm, width), nn::ReLU(true),
                            conv(width, width, 3, stride), norm2d(norm, width), nn::ReLU(true),
                            conv(width, out, 1, 1), norm2d(norm, out));
    } else {
      body = nn::Sequential(conv(in, width, 3, stride), norm2d(norm, width), nn::ReLU(true),
                            conv(width, out, 3, 1), norm2d(norm, out));
    }
    register_module("body", body);
    if (stride != 1 || in != out) {
      downsample = register_module("downsample", nn::Sequential(conv(in, out, 1, stride), norm2d(norm, out)));
    }
  }
  torch::Tensor forward(const torch::Tensor& x) {
    const torch::Tensor identity = downsample ? downsample->forward(x) : x;
    return torch::relu(body->forward(x) + identity);
  }
  nn::Sequential body{nullptr}, downsample{nullptr};
};
TORCH_MODULE(Block);

struct Layout {
  bool bottleneck;
  std::vector<int> blocks;
};

Layout layoutOf(int depth) {
  switch (depth) {
    case 18:
      return {false, {2, 2, 2, 2}};
    case 34:
      return {false, {3, 4, 6, 3}};
    case 50:
      return {true, {3, 4, 6, 3}};
    case 101:
      return {true, {3, 4, 23, 3}};
  }
  throw std::invalid_argument("backbone: depth " + std::to_string(depth) + " is not one of: 18, 34, 50, 101");
}

}  // namespace

ResNetImpl::ResNetImpl(const BackboneOptions& options) : options_(options) {
  const Layout layout = layoutOf(options.depth);
  const int64_t w = options.base_width;
  stem = register_module("stem", nn::Sequential(conv(3, w, 7, 2), norm2d(options.norm, w), nn::ReLU(true),
                                                nn::MaxPool2d(nn::MaxPool2dOptions(3).stride(2).padding(1))));
  int64_t in = w;
  for (int s = 0; s < 4; ++s) {
    const int64_t width = w << s;
    nn::Sequential stage;
    for (int b = 0; b < layout.blocks[s]; ++b) {
      stage->push_back(Block(layout.bottleneck, in, width, (b == 0 && s > 0) ? 2 : 1, options.norm));
      in = layout.bottleneck ? width * 4 : width;
    }
    stages_.push_back(register_module("layer" + std::to_string(s + 1), stage));
    stage_channels_.push_back(in);
  }
  for (int s : options.out_stages) {
    if (s < 0 || s > 3) throw std::invalid_argument("backbone: out_stages hold stage indices 0-3");
  }
}

std::vector<torch::Tensor> ResNetImpl::forward(const torch::Tensor& images) {
  std::vector<torch::Tensor> all;
  torch::Tensor x = stem->forward(images);
  for (auto& stage : stages_) {
    x = stage->forward(x);
    all.push_back(x);
  }
  std::vector<torch::Tensor> out;
  for (int s : options_.out_stages) out.push_back(all[static_cast<std::size_t>(s)]);
  return out;
}

std::vector<int64_t> ResNetImpl::outChannels() const {
  std::vector<int64_t> out;
  for (int s : options_.out_stages) out.push_back(stage_channels_[static_cast<std::size_t>(s)]);
  return out;
}

FpnImpl::FpnImpl(const FpnOptions& options) : options_(options) {
  if (options.num_outs < static_cast<int>(options.in_channels.size())) {
    throw std::invalid_argument("fpn: num_outs must be at least the number of inputs");
  }
  for (std::size_t i = 0; i < options.in_channels.size(); ++i) {
    lateral_.push_back(
        register_module("lateral" + std::to_string(i),
                        nn::Conv2d(nn::Conv2dOptions(options.in_channels[i], options.out_channels, 1))));
    output_.push_back(register_module(
        "output" + std::to_string(i),
        nn::Conv2d(nn::Conv2dOptions(options.out_channels, options.out_channels, 3).padding(1))));
  }
  for (int i = static_cast<int>(options.in_channels.size()); i < options.num_outs; ++i) {
    extra_.push_back(register_module(
        "extra" + std::to_string(i),
        nn::Conv2d(nn::Conv2dOptions(options.out_channels, options.out_channels, 3).stride(2).padding(1))));
  }
}

std::vector<torch::Tensor> FpnImpl::forward(const std::vector<torch::Tensor>& features) {
  if (features.size() != lateral_.size())
    throw std::invalid_argument("fpn: one feature map per input level needed");
  std::vector<torch::Tensor> lat;
  for (std::size_t i = 0; i < features.size(); ++i) lat.push_back(lateral_[i]->forward(features[i]));
  for (std::size_t i = lat.size() - 1; i > 0; --i) {  // top-down: upsample and add
    lat[i - 1] =
        lat[i - 1] + nn::functional::interpolate(
                         lat[i], nn::functional::InterpolateFuncOptions()
                                     .size(std::vector<int64_t>{lat[i - 1].size(2), lat[i - 1].size(3)})
                                     .mode(torch::kNearest));
  }
  std::vector<torch::Tensor> out;
  for (std::size_t i = 0; i < lat.size(); ++i) out.push_back(output_[i]->forward(lat[i]));
  for (auto& e : extra_) out.push_back(e->forward(out.back()));  // BEVFormer's add_extra_convs='on_output'
  return out;
}

int64_t parameterCount(const torch::nn::Module& module) {
  int64_t n = 0;
  for (const auto& p : module.parameters()) n += p.numel();
  return n;
}

namespace {

// This module's name of a torchvision ResNet key, or "" for keys it has no place for (fc.*).
std::string ownName(const std::string& key, bool bottleneck) {
  static const std::regex stem(R"(^(conv1|bn1)\.(.+)$)");
  static const std::regex block(R"(^(layer[1-4]\.\d+)\.(conv|bn)([1-3])\.(.+)$)");
  std::smatch m;
  if (std::regex_match(key, m, stem)) return std::string("stem.") + (m[1] == "conv1" ? "0" : "1") + "." + m[2].str();
  if (std::regex_match(key, m, block)) {
    // Body order: conv, norm, relu per unit: unit k's conv at 3 (k - 1), its norm one after.
    const int k = std::stoi(m[3].str());
    if (!bottleneck && k == 3) return "";
    const int index = 3 * (k - 1) + (m[2] == "bn" ? 1 : 0);
    return m[1].str() + ".body." + std::to_string(index) + "." + m[4].str();
  }
  if (key.find(".downsample.") != std::string::npos) return key;
  return "";
}

}  // namespace

int64_t loadTorchvisionResNet(ResNetImpl& net, const std::filesystem::path& file) {
  const std::string what = "torchvision weights " + file.string();
  requireRegularFileIfPresent(file);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(what + ": cannot open the file");
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  torch::IValue value;
  try {
    value = torch::pickle_load(bytes);
  } catch (const c10::Error& e) {
    throw std::runtime_error(what + ": not a torch.save file: " + e.what_without_backtrace());
  }
  if (!value.isGenericDict()) throw std::runtime_error(what + ": not a state dict (save dict(model.state_dict()))");
  const bool bottleneck = layoutOf(net.options().depth).bottleneck;
  auto params = net.named_parameters();
  auto buffers = net.named_buffers();
  std::map<std::string, bool> filled;
  for (const auto& p : params) filled[p.key()] = false;
  int64_t copied = 0;
  torch::NoGradGuard no_grad;
  for (const auto& item : value.toGenericDict()) {
    if (!item.key().isString() || !item.value().isTensor()) {
      throw std::runtime_error(what + ": an entry that is not a name and a tensor (save dict(model.state_dict()))");
    }
    const std::string key = item.key().toStringRef();
    const std::string name = ownName(key, bottleneck);
    torch::Tensor* target = name.empty() ? nullptr : params.find(name);
    if (!target) target = name.empty() ? nullptr : buffers.find(name);
    if (!target) continue;  // fc.*, or BatchNorm statistics in a GroupNorm net
    const torch::Tensor source = item.value().toTensor();
    if (source.sizes() != target->sizes()) {
      throw std::runtime_error(what + ": " + key + " has shape " + c10::str(source.sizes()) + ", " + name + " here " +
                               c10::str(target->sizes()) + " (another depth or width?)");
    }
    target->copy_(source);
    filled[name] = true;
    ++copied;
  }
  for (const auto& [name, done] : filled) {
    if (!done) throw std::runtime_error(what + ": has no weight for " + name + " (not a torchvision ResNet-" +
                                        std::to_string(net.options().depth) + "?)");
  }
  return copied;
}

}  // namespace occloop
