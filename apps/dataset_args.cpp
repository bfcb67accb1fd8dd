#include "apps/dataset_args.hpp"

#include "apps/commands.hpp"
#include "core/config/yaml_config.hpp"
#include "core/formats/nuscenes/dataset.hpp"

namespace occloop::apps {

void addDatasetOptions(CLI::App* sub, DatasetArgs& args) {
  sub->add_option("--dataroot", args.dataroot, "Dataroot (default: the default synthetic set, generated or reused)");
  sub->add_option("--synth-config", args.synth_config, "Synthetic set config when no dataroot is given")->capture_default_str();
  sub->add_option("--cache", args.cache, "Where generated sets are kept (default: $OCCLOOP_CACHE or .cache)");
}

std::filesystem::path resolveDataroot(const DatasetArgs& args) {
  return !args.dataroot.empty() ? std::filesystem::path(args.dataroot) : ensureSynthSet(args.synth_config, args.cache);
}

void requireVersionFolder(const std::filesystem::path& dataroot, const std::string& version, const std::string& config) {
  if (const std::string problem = nuscenes::versionFolderProblem(dataroot, version); !problem.empty()) {
    throw ConfigError(config + ": key 'version': '" + version + "': " + problem);
  }
}

}  // namespace occloop::apps
