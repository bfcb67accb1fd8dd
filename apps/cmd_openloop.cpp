// occloop openloop --config ... --dataroot ... --out ...: the open-loop comparison table.

#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "apps/commands.hpp"
#include "core/config/yaml_config.hpp"
#include "sim/openloop/openloop_experiment.hpp"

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

}  // namespace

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
