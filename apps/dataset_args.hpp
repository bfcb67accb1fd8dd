#pragma once
// Where a command's logs come from: `--dataroot`, or the default synthetic set (generated or reused).

#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>

namespace occloop::apps {

struct DatasetArgs {
  std::string dataroot;
  std::string synth_config = "configs/synth/default.yaml";
  std::string cache;
};
void addDatasetOptions(CLI::App* sub, DatasetArgs& args);
std::filesystem::path resolveDataroot(const DatasetArgs& args);

}  // namespace occloop::apps
