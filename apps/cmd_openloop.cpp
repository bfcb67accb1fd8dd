// occloop openloop --config ... --dataroot ... --out ...: the open-loop comparison table.

#include <fmt/format.h>

#include <cstdlib>
#include <iostream>
#include <memory>

#include "apps/commands.hpp"
#include "core/config/yaml_config.hpp"
#include "sim/openloop/openloop_experiment.hpp"
#include "sim/synth/synth_logs.hpp"

namespace occloop::apps {
namespace {

struct OpenLoopArgs {
  std::string config = "configs/experiments/compare.yaml";
  std::string dataroot;
  std::string out = "results/openloop";
  int max_samples = -1;
  std::string export_dir;
};

int runOpenLoopCommand(const OpenLoopArgs& args) {
  auto config = loadYamlFile<OpenLoopConfig>(args.config);
  if (args.max_samples >= 0) config.max_samples = args.max_samples;
  if (!args.export_dir.empty()) config.export_dir = args.export_dir;
  const auto rows = runOpenLoop(config, args.dataroot, args.out);
  std::cout << summaryMarkdown(rows);
  std::cout << "\nwritten: " << args.out << "/{results.jsonl, summary.json, summary.md, config.resolved.yaml}\n";
  return 0;
}

struct CompareArgs {
  std::string synth_config = "configs/synth/default.yaml";
  std::string experiment = "configs/experiments/compare.yaml";
  std::string cache;
  std::string out = "results/compare";
};

// The embedded default: generate (or reuse) the synthetic set, then the comparison.
int runCompare(const CompareArgs& args) {
  const auto synth = loadYamlFile<SynthConfig>(args.synth_config);
  const std::string text = emitYaml(toYaml(synth));
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  const char* env = std::getenv("OCCLOOP_CACHE");
  const std::filesystem::path cache = !args.cache.empty() ? args.cache : env ? env : ".cache";
  const std::filesystem::path dataroot = cache / fmt::format("synth-{:016x}", h);
  const SynthSummary s = generateSynthLogs(synth, dataroot, std::filesystem::path(args.synth_config).parent_path());
  std::cout << fmt::format("default set {}: {} key frames ({} scenes generated now, {} reused)\n", dataroot.string(),
                           s.key_frames, s.scenes_written, s.scenes_reused);
  OpenLoopArgs ol;
  ol.config = args.experiment;
  ol.dataroot = dataroot.string();
  ol.out = args.out;
  return runOpenLoopCommand(ol);
}

}  // namespace

Command addCompareCommand(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* sub = app.add_subcommand("compare", "Generate (or reuse) the default synthetic set and run the open-loop comparison");
  sub->add_option("--synth-config", args->synth_config, "Synthetic set config")->capture_default_str()->check(CLI::ExistingFile);
  sub->add_option("--config", args->experiment, "Experiment config")->capture_default_str()->check(CLI::ExistingFile);
  sub->add_option("--cache", args->cache, "Where generated sets are kept (default: $OCCLOOP_CACHE or .cache)");
  sub->add_option("--out", args->out, "Results folder")->capture_default_str();
  return {sub, [args] { return runCompare(*args); }};
}

Command addOpenLoopCommand(CLI::App& app) {
  auto args = std::make_shared<OpenLoopArgs>();
  CLI::App* sub = app.add_subcommand("openloop", "Open-loop planning comparison on a nuScenes-layout dataroot");
  sub->add_option("--config", args->config, "Experiment config")->capture_default_str()->check(CLI::ExistingFile);
  sub->add_option("--dataroot", args->dataroot, "Dataroot (e.g. a synthetic set)")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--out", args->out, "Results folder (a rerun resumes)")->capture_default_str();
  sub->add_option("--max-samples", args->max_samples, "Limit the number of samples (0: all)");
  sub->add_option("--export", args->export_dir, "Write what the metrics consumed per sample as .npz into this folder");
  return {sub, [args] { return runOpenLoopCommand(*args); }};
}

}  // namespace occloop::apps
