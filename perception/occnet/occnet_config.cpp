#include "perception/occnet/occnet_config.hpp"

#include <stdexcept>

#include "core/config/yaml_config.hpp"

namespace occloop {


void checkOccNetConfig(const OccNetConfig& c, const std::string& source) {
  auto fail = [&](const std::string& key, const std::string& why) {
    throw std::invalid_argument(source + ": model." + key + ": " + why);
  };
  const auto& r = c.grid.range;
  if (!(r[0] < r[3] && r[1] < r[4] && r[2] < r[5])) fail("grid.range", "each minimum must be below its maximum");
  if (c.decoder.z.empty() || c.decoder.z.size() != c.decoder.channels.size())
    fail("decoder", "z and channels need one entry per stage");
  for (const int64_t ch : c.decoder.channels) {
    if (ch % c.encoder.heads != 0) fail("decoder.channels", std::to_string(ch) + " does not split into encoder.heads");
  }
  if (c.encoder.embed_dims % c.encoder.heads != 0 || c.encoder.embed_dims % 2 != 0)
    fail("encoder.embed_dims", "must be even and split into encoder.heads");
  if (c.encoder.spatial_points % c.encoder.anchors != 0)
    fail("encoder.spatial_points", "must be a multiple of encoder.anchors");
  if (c.fpn.levels < static_cast<int>(c.backbone.out_stages.size()))
    fail("fpn.levels", "must be at least the number of backbone.out_stages");
  if (c.input.channels.empty() || c.input.channels.size() > 32) fail("input.channels", "one to 32 cameras");
  if (c.backbone.out_stages.empty()) fail("backbone.out_stages", "needs at least one stage");
}

OccExperimentConfig loadOccExperimentConfig(const std::string& path) {
  auto config = loadYamlFile<OccExperimentConfig>(path);
  try {
    checkOccNetConfig(config.model, path);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  if (config.model.heads.classes != kOpenOccClasses) {
    throw ConfigError(path + ": model.heads.classes: " + std::to_string(config.model.heads.classes) +
                      "; train-occ reads OpenOcc labels, " + std::to_string(kOpenOccClasses) + " classes and free");
  }
  const auto& pos = config.train.losses.segmentation_pos_weight;
  if (!pos.empty() && static_cast<int64_t>(pos.size()) != config.model.heads.segmentation_classes) {
    throw ConfigError(path + ": train.losses.segmentation_pos_weight: " + std::to_string(pos.size()) +
                      " weights for model.heads.segmentation_classes " +
                      std::to_string(config.model.heads.segmentation_classes));
  }
  return config;
}

}  // namespace occloop
