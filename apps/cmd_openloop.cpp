// occloop openloop --config ... --dataroot ... --out ...: the open-loop comparison table.

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>

#include "apps/cli_checks.hpp"
#include "apps/commands.hpp"
#include "apps/dataset_args.hpp"
#include "core/formats/file_lock.hpp"
#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "core/math/hash.hpp"
#include "sim/closedloop/closed_loop_experiment.hpp"
#include "sim/openloop/openloop_experiment.hpp"
#include "sim/sweep/sweep.hpp"
#include "sim/pipeline/process_pool.hpp"
#include "sim/pipeline/run_info.hpp"
#include "sim/synth/synth_logs.hpp"

namespace occloop::apps {
namespace {

struct OpenLoopArgs {
  std::string config = "configs/experiments/compare.yaml";
  std::string dataroot;
  std::string out = "results/openloop";
  int max_samples = -1;
  std::string export_dir;
  std::string pdms;  // a PDMS experiment: its constants score the rows on the same key frames
};

// The section of a summary.md that starts with `heading` (to the next "## " heading), or "".
std::string markdownSection(const std::string& md, const std::string& heading) {
  const auto at = md.find(heading);
  if (at == std::string::npos) return "";
  const auto next = md.find("\n## ", at + heading.size());
  return md.substr(at, next == std::string::npos ? std::string::npos : next + 1 - at);
}

// NAVSIM's PDMS and EPDMS of the open loop's rows on its key frames (a PDMS experiment's constants,
// its rows replaced by the open loop's) into <out>/pdms/, and the loops side by side (L2, Col,
// Col-occ and PDMS of the same samples) and the EPDMS table appended to the open loop's summary.md.
void addPdms(const OpenLoopArgs& args, const OpenLoopConfig& config) {
  const std::filesystem::path out(args.out);
  if (loadYamlFile<ClosedLoopExperimentConfig>(args.pdms).logs.mode != "pdms") {
    throw ConfigError(args.pdms + ": logs.mode: --pdms takes a PDMS experiment (logs.mode: pdms, e.g. "
                                  "configs/experiments/pdms_logs.yaml)");
  }
  ClosedLoopSelection sel;
  sel.dataroot = args.dataroot;
  sel.version = config.version;
  sel.split = config.split;
  sel.rows = config.rows;
  sel.scenes = config.samples.scenes.empty() ? splitScenes(args.dataroot, config.split) : config.samples.scenes;
  sel.open_loop_summary = std::filesystem::absolute(out / "summary.json").string();
  runClosedLoop(args.pdms, out / "pdms", sel);
  const std::string md = readFileText(out / "pdms" / "summary.md");
  const std::string side = markdownSection(md, "## The loops side by side");
  const std::string v2 = markdownSection(md, "## NAVSIM v2's EPDMS");
  writeFileAtomically(out / "summary.md", readFileText(out / "summary.md") + "\n# NAVSIM's PDM score of these rows on these key frames (pdms/)\n\n" + side +
                                              "\n" + v2);
}

int runOpenLoopCommand(const OpenLoopArgs& args) {
  auto config = loadYamlFile<OpenLoopConfig>(args.config);
  if (args.max_samples >= 0) config.max_samples = args.max_samples;
  if (!args.export_dir.empty()) config.export_dir = args.export_dir;
  requireVersionFolder(args.dataroot, config.version, args.config);
  const OutputFolderLock lock(args.out, "openloop");
  try {
    runOpenLoop(config, args.dataroot, args.out);
    if (!args.pdms.empty()) addPdms(args, config);
  } catch (const ConfigError& e) {  // found while running (a row's planner file, its horizon): name the experiment
    throw ConfigError(args.config + ": " + e.what());
  }
  std::cout << readFileText(std::filesystem::path(args.out) / "summary.md");  // the tables and the paired differences
  std::cout << "\nwritten: " << args.out
            << "/{results.jsonl, summary.json, summary.md, paired_differences.json, config.resolved.yaml"
            << (args.pdms.empty() ? "" : ", pdms/") << "}\n";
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
  const std::filesystem::path dataroot = ensureSynthSet(args.synth_config, args.cache);
  OpenLoopArgs ol;
  ol.config = args.experiment;
  ol.dataroot = dataroot.string();
  ol.out = args.out;
  return runOpenLoopCommand(ol);
}

struct SweepArgs {
  std::string config;
  DatasetArgs dataset;
  std::string out;
  int jobs = 2;
  std::optional<std::uint64_t> seed;  // overrides the config's scenario_seed
};

// Each variant is `occloop openloop` (or `occloop closedloop`) in a child process, its output in
// <dir>/log.txt.
ChildJob variantJob(const SweepVariant& v, const std::string& dataroot, const std::optional<std::uint64_t>& seed) {
  if (v.closed_loop) {
    std::vector<std::string> args = {currentExecutable().string(), "closedloop", "--config", v.experiment_file.string(),
                                     "--out", v.dir.string()};
    if (seed) args.insert(args.end(), {"--seed", std::to_string(*seed)});
    return {args, v.dir / "log.txt"};
  }
  return {{currentExecutable().string(), "openloop", "--config", v.experiment_file.string(), "--dataroot", dataroot,
           "--out", v.dir.string()},
          v.dir / "log.txt"};
}

int runSweep(const SweepArgs& args) {
  auto cfg = loadYamlFile<SweepConfig>(args.config);
  if (args.seed) cfg.scenario_seed = args.seed;
  checkSweepSize(cfg, args.config);
  const std::filesystem::path out =
      !args.out.empty() ? std::filesystem::path(args.out) : std::filesystem::path("results/sweep") / std::filesystem::path(args.config).stem();
  const OutputFolderLock lock(out, "sweep");
  saveYamlFile(toYaml(cfg), out / "sweep.resolved.yaml");
  writeRunInfo(out, "sweep");
  const auto variants = prepareSweep(cfg, std::filesystem::path(args.config).parent_path(), out);
  // A closed-loop sweep drives in its scenarios; only open-loop variants replay a dataset.
  const bool closed = !variants.empty() && variants.front().closed_loop;
  const std::string dataroot = closed ? std::string() : std::filesystem::absolute(resolveDataroot(args.dataset)).string();
  std::cout << fmt::format("sweep: {} variants, {} at a time; each writes <out>/<variant>/log.txt\n", variants.size(), args.jobs);
  std::vector<ChildJob> jobs;
  for (const auto& v : variants) jobs.push_back(variantJob(v, dataroot, cfg.scenario_seed));
  std::size_t finished = 0;
  const auto t0 = std::chrono::steady_clock::now();
  // A variant that failed (an error, or a signal that killed it) is named with how it ended; its
  // folder keeps what it finished, and a rerun of the sweep resumes it.
  const std::size_t failed = runChildProcesses(jobs, args.jobs, [&](std::size_t i, const ChildOutcome& outcome) {
    const SweepVariant& v = variants[i];
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string how = outcome.ok ? "done" : "FAILED (" + outcome.describe() + ")";
    std::cout << fmt::format("[{}/{}] {} {} ({:.0f} s since the start){}\n", ++finished, variants.size(), v.name, how,
                             s, outcome.ok ? "" : "; see " + (v.dir / "log.txt").string())
              << std::flush;
  });
  std::cout << summarizeSweep(variants, out);
  std::cout << "\nwritten: " << out.string() << "/{sweep.md, sweep.json, sweep.png, <variant>/...}\n";
  return failed == 0 ? 0 : 1;
}

}  // namespace

Command addSweepCommand(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sub = app.add_subcommand("sweep", "Cost-function ablations: planner variants as open- or closed-loop runs in parallel processes");
  sub->add_option("--config", args->config, "Sweep config (configs/experiments/sweep_*.yaml)")->required()->check(CLI::ExistingFile);
  addDatasetOptions(sub, args->dataset);
  sub->add_option("--out", args->out, "Results folder (default: results/sweep/<config name>; a rerun resumes)");
  sub->add_option("--jobs", args->jobs, "Variants run at once")
      ->capture_default_str()
      ->check(inDomain(Domain::closed(1, 256)));
  sub->add_option("--seed", args->seed,
                  "Closed loop: run every scenario with this seed instead of its own (the config's scenario_seed; "
                  "tune on some seeds, report on others)");
  return {sub, [args] { return runSweep(*args); }};
}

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
  sub->add_option("--max-samples", args->max_samples, "Limit the number of samples (0: all)")
      ->check(inDomain(Domain::closed(0, 100000000)));
  sub->add_option("--export", args->export_dir, "Write what the metrics consumed per sample as .npz into this folder");
  sub->add_option("--pdms", args->pdms,
                  "Also NAVSIM's PDMS and EPDMS of the rows on the same key frames (one plan each, tracked over the "
                  "horizon against the logged agents) with this PDMS experiment's constants, its rows replaced by the "
                  "open loop's (e.g. configs/experiments/pdms_logs.yaml): <out>/pdms/, and the tables in summary.md")
      ->check(CLI::ExistingFile);
  return {sub, [args] { return runOpenLoopCommand(*args); }};
}

}  // namespace occloop::apps
