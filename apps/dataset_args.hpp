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
// The synthetic set of a config in the cache (`cache`, else $OCCLOOP_CACHE, else .cache), keyed by
// the resolved config: generated now, or reused when complete. Prints what it did.
std::filesystem::path ensureSynthSet(const std::string& synth_config, const std::string& cache);
std::filesystem::path resolveDataroot(const DatasetArgs& args);
// Throws ConfigError naming `config` and its key 'version' unless <dataroot>/<version> is a folder.
void requireVersionFolder(const std::filesystem::path& dataroot, const std::string& version, const std::string& config);

}  // namespace occloop::apps
