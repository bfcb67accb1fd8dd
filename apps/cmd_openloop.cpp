// occloop openloop --config ... --dataroot ... --out ...: the open-loop comparison table.

#include <fmt/format.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <iostream>
#include <memory>

#include "apps/commands.hpp"
#include "apps/log_inputs.hpp"
#include "core/config/yaml_config.hpp"
#include "core/math/hash.hpp"
#include "sim/openloop/openloop_experiment.hpp"
#include "sim/openloop/sweep.hpp"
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

}  // namespace

// The synthetic set of a config in the cache (generated now, or reused when complete).
std::filesystem::path ensureSynthSet(const std::string& synth_config, const std::string& cache_arg) {
  const auto synth = loadYamlFile<SynthConfig>(synth_config);
  const std::string text = emitYaml(toYaml(synth));
  const std::uint64_t h = fnv1a64(text);
  const char* env = std::getenv("OCCLOOP_CACHE");
  const std::filesystem::path cache = !cache_arg.empty() ? cache_arg : env ? env : ".cache";
  const std::filesystem::path dataroot = cache / fmt::format("synth-{:016x}", h);
  const SynthSummary s = generateSynthLogs(synth, dataroot, std::filesystem::path(synth_config).parent_path());
  std::cout << fmt::format("default set {}: {} key frames ({} scenes generated now, {} reused)\n", dataroot.string(),
                           s.key_frames, s.scenes_written, s.scenes_reused);
  return dataroot;
}

namespace {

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
};

// Runs `occloop openloop` for one variant as a child process, its output in <dir>/log.txt.
pid_t spawnVariant(const SweepVariant& v, const std::string& dataroot) {
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const std::string exp = v.experiment_file.string(), out = v.dir.string(), log = (v.dir / "log.txt").string();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("sweep: fork failed");
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    const char* argv[] = {self.c_str(), "openloop", "--config", exp.c_str(), "--dataroot", dataroot.c_str(), "--out", out.c_str(), nullptr};
    execv(self.c_str(), const_cast<char* const*>(argv));
    _exit(127);
  }
  return pid;
}

int runSweep(const SweepArgs& args) {
  const auto cfg = loadYamlFile<SweepConfig>(args.config);
  const std::filesystem::path out =
      !args.out.empty() ? std::filesystem::path(args.out) : std::filesystem::path("results/sweep") / std::filesystem::path(args.config).stem();
  std::filesystem::create_directories(out);
  saveYamlFile(toYaml(cfg), out / "sweep.resolved.yaml");
  const std::string dataroot = std::filesystem::absolute(resolveDataroot(args.dataset)).string();
  const auto variants = prepareSweep(cfg, std::filesystem::path(args.config).parent_path(), out);
  std::cout << fmt::format("sweep: {} variants, {} at a time; each writes <out>/<variant>/log.txt\n", variants.size(), args.jobs);
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0, finished = 0, failed = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (finished < variants.size()) {
    while (next < variants.size() && static_cast<int>(running.size()) < std::max(1, args.jobs)) {
      running[spawnVariant(variants[next], dataroot)] = next;
      ++next;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) throw std::runtime_error("sweep: waitpid failed");
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const SweepVariant& v = variants[it->second];
    running.erase(it);
    ++finished;
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    failed += ok ? 0 : 1;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << fmt::format("[{}/{}] {} {} ({:.0f} s since the start){}\n", finished, variants.size(), v.name,
                             ok ? "done" : "FAILED", s, ok ? "" : "; see " + (v.dir / "log.txt").string())
              << std::flush;
  }
  std::cout << summarizeSweep(variants, out);
  std::cout << "\nwritten: " << out.string() << "/{sweep.md, sweep.json, sweep.png, <variant>/...}\n";
  return failed == 0 ? 0 : 1;
}

}  // namespace

Command addSweepCommand(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sub = app.add_subcommand("sweep", "Cost-function ablations: planner variants as open-loop runs in parallel processes");
  sub->add_option("--config", args->config, "Sweep config (configs/experiments/sweep_*.yaml)")->required()->check(CLI::ExistingFile);
  addDatasetOptions(sub, args->dataset);
  sub->add_option("--out", args->out, "Results folder (default: results/sweep/<config name>; a rerun resumes)");
  sub->add_option("--jobs", args->jobs, "Variants run at once")->capture_default_str()->check(CLI::PositiveNumber);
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
  sub->add_option("--max-samples", args->max_samples, "Limit the number of samples (0: all)");
  sub->add_option("--export", args->export_dir, "Write what the metrics consumed per sample as .npz into this folder");
  return {sub, [args] { return runOpenLoopCommand(*args); }};
}

}  // namespace occloop::apps
