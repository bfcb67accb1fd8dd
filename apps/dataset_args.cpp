#include "apps/dataset_args.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <cstdlib>
#include <iostream>

#include "core/config/yaml_config.hpp"
#include "core/formats/nuscenes/dataset.hpp"
#include "core/math/hash.hpp"
#include "sim/synth/synth_logs.hpp"

namespace occloop::apps {

std::filesystem::path ensureSynthSet(const std::string& synth_config, const std::string& cache_arg) {
  const auto synth = loadYamlFile<SynthConfig>(synth_config);
  const std::uint64_t h = fnv1a64(synthResolvedText(synth));
  const char* env = std::getenv("OCCLOOP_CACHE");
  const std::filesystem::path cache = !cache_arg.empty() ? cache_arg : env ? env : ".cache";
  const std::filesystem::path dataroot = cache / fmt::format("synth-{:016x}", h);
  const SynthSummary s = generateSynthLogs(synth, dataroot, std::filesystem::path(synth_config).parent_path());
  std::cout << fmt::format("default set {}: {} key frames ({} scenes generated now, {} reused)\n", dataroot.string(),
                           s.key_frames, s.scenes_written, s.scenes_reused);
  return dataroot;
}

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
