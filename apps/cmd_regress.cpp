// occloop regress [SCENARIOS...] --config <closed-loop experiment> [--filter TAG] [--jobs N]
//   [--timeout S] [--shard i/N] [--baseline DIR] [--update-baseline DIR] --out DIR: the scenario
//   library x the experiment's rows, each case its own closedloop process; exit code 2 when a case
//   failed or erred (with --baseline: when a case regressed against it); 1: bad input.
// occloop merge DIR... --out DIR: shard folders into one run's reports.

#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <regex>

#include "apps/cli_checks.hpp"
#include "apps/commands.hpp"
#include "core/formats/file_lock.hpp"
#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "sim/pipeline/process_pool.hpp"
#include "sim/regress/regression.hpp"

namespace occloop::apps {
namespace {

constexpr int kCasesFailed = 2;

struct RegressArgs {
  std::vector<std::string> scenarios = {"scenarios"};
  std::string config = "configs/experiments/regress_default.yaml";
  std::string out = "results/regress";
  std::vector<std::string> tags;
  int jobs = 2;
  double timeout_s = 900;
  std::string shard = "1/1";
  std::string baseline, update_baseline;
  std::string tolerances = "configs/regress/tolerances.yaml";
};

struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
};

std::pair<int, int> parseShard(const std::string& text) {
  std::smatch m;
  if (!std::regex_match(text, m, std::regex(R"((\d+)/(\d+))"))) {
    throw ConfigError("--shard '" + text + "': give i/N (e.g. 2/4)");
  }
  return {std::stoi(m[1]), std::stoi(m[2])};
}

int runRegressCommand(const RegressArgs& args) {
  RegressOptions o;
  for (const auto& s : args.scenarios) o.inputs.emplace_back(s);
  o.config = args.config;
  o.out = args.out;
  o.tags = args.tags;
  o.jobs = args.jobs;
  o.timeout_s = args.timeout_s;
  std::tie(o.shard_index, o.shard_count) = parseShard(args.shard);
  o.program = currentExecutable();
  o.baseline = args.baseline;
  o.update_baseline = args.update_baseline;
  if (!args.baseline.empty()) o.tolerances = args.tolerances;
  const OutputFolderLock lock(args.out, "regress");
  const RegressReport r = runRegress(o);
  const std::string md = readFileText(std::filesystem::path(args.out) / "summary.md");
  std::cout << "\n" << md.substr(0, md.find("\n## Scenario x row")) << "\n";
  std::cout << fmt::format("regress: {} cases: {} passed, {} failed, {} expected failures, {} unexpected passes, {} errors\n",
                           r.cases, r.passed, r.failed, r.expected_failures, r.unexpected_passes, r.errors);
  if (r.regressions >= 0) {
    std::cout << fmt::format("regress: {} regressions against the baseline {} (baseline_comparison.json; listed in summary.md)\n",
                             r.regressions, args.baseline);
  }
  if (!args.update_baseline.empty()) std::cout << "regress: baseline written to " << args.update_baseline << "/\n";
  std::cout << "written: " << args.out << "/{results.jsonl, summary.md, summary.json, junit.xml, scenarios/, cases/}\n";
  return r.ok() ? 0 : kCasesFailed;
}

int runMergeCommand(const MergeArgs& args) {
  std::vector<std::filesystem::path> dirs(args.dirs.begin(), args.dirs.end());
  const OutputFolderLock lock(args.out, "merge");
  const RegressReport r = mergeRegressRuns(dirs, args.out);
  std::cout << fmt::format("merge: {} folders, {} cases: {} passed, {} failed, {} expected failures, {} errors -> {}/\n",
                           dirs.size(), r.cases, r.passed, r.failed, r.expected_failures, r.errors, args.out);
  return r.ok() ? 0 : kCasesFailed;
}

}  // namespace

Command addRegressCommand(CLI::App& app) {
  auto args = std::make_shared<RegressArgs>();
  CLI::App* sub = app.add_subcommand(
      "regress", "Scenario regression: a scenario library x rows in SUMO, pass criteria per scenario, JUnit XML");
  sub->add_option("scenarios", args->scenarios, "Scenario files and folders of them")->capture_default_str();
  sub->add_option("--config", args->config, "Closed-loop experiment whose rows (and params, scoring) drive")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  sub->add_option("--out", args->out, "Results folder (a rerun resumes)")->capture_default_str();
  sub->add_option("--filter", args->tags, "Only scenarios with this tag (repeatable: any of them)")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub->add_option("--jobs", args->jobs, "Cases run at once")
      ->capture_default_str()
      ->check(inDomain(Domain::closed(1, 256)));
  sub->add_option("--timeout", args->timeout_s,
                  "Seconds a case may run before it is killed and recorded as an error")
      ->capture_default_str()
      ->check(inDomain(Domain::positive()));
  sub->add_option("--shard", args->shard, "Run shard i of N (by scenario name)")->capture_default_str();
  sub->add_option("--baseline", args->baseline, "A stored run (a regression folder or a baseline) to compare with")
      ->check(CLI::ExistingDirectory);
  sub->add_option("--tolerances", args->tolerances, "What counts as a regression against the baseline")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  sub->add_option("--update-baseline", args->update_baseline, "Write this run's results as a baseline into this folder");
  return {sub, [args] { return runRegressCommand(*args); }};
}

Command addMergeCommand(CLI::App& app) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* sub = app.add_subcommand("merge", "Merge the folders of regression shards into one run's reports");
  sub->add_option("dirs", args->dirs, "Shard result folders")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--out", args->out, "The merged folder")->required();
  return {sub, [args] { return runMergeCommand(*args); }};
}

}  // namespace occloop::apps
