// occloop closedloop --config ... --out ... [--scenario FILE] [--row NAME]: rows x scenarios in SUMO;
// with --dataroot DIR [--version V] [--split S], rows x the logged scenes of a nuScenes-layout
// dataroot in nuPlan's non-reactive closed loop (configs/experiments/closedloop_logs.yaml).

#include <iostream>
#include <memory>

#include "apps/commands.hpp"
#include "core/formats/file_lock.hpp"
#include "core/formats/file_io.hpp"
#include "sim/closedloop/closed_loop_experiment.hpp"
#include "sim/closedloop/episode_plots.hpp"

namespace occloop::apps {
namespace {

struct ClosedLoopArgs {
  std::string config = "configs/experiments/closedloop_default.yaml";
  std::string out = "results/closedloop";
  ClosedLoopSelection selection;
  std::uint64_t seed = 0;
};

int runClosedLoopCommand(const ClosedLoopArgs& args) {
  const OutputFolderLock lock(args.out, "closedloop");
  runClosedLoop(args.config, args.out, args.selection);
  // The table, the paired differences and the ranks (the episodes' picture links stay in the file).
  const std::string md = readFileText(std::filesystem::path(args.out) / "summary.md");
  std::cout << md.substr(0, md.find("\n## Episodes"));
  std::cout << "\nwritten: " << args.out
            << "/{results.jsonl, summary.json, summary.md, comparison.json, config.resolved.yaml, run_info.yaml, episodes/}\n";
  return 0;
}

struct RenderEpisodeArgs {
  std::string dir;
};

int runRenderEpisode(const RenderEpisodeArgs& args) {
  const int n = renderEpisodes(args.dir);
  if (n == 0) throw std::runtime_error(args.dir + ": no episodes/<scenario>/<row>.jsonl below it");
  std::cout << "render-episode: " << n << " episode pictures (episodes/<scenario>/<row>.png, .bev.png, .mp4)\n";
  return 0;
}

}  // namespace

Command addRenderEpisodeCommand(CLI::App& app) {
  auto args = std::make_shared<RenderEpisodeArgs>();
  CLI::App* sub = app.add_subcommand("render-episode", "Redraw the pictures of closed-loop episodes from their stored time series");
  sub->add_option("dir", args->dir, "A closed-loop results folder (or one below it)")->required()->check(CLI::ExistingDirectory);
  return {sub, [args] { return runRenderEpisode(*args); }};
}

Command addClosedLoopCommand(CLI::App& app) {
  auto args = std::make_shared<ClosedLoopArgs>();
  CLI::App* sub = app.add_subcommand("closedloop", "Planners drive the ego through SUMO traffic that reacts to it, scored like nuPlan");
  CLI::Option* config = sub->add_option("--config", args->config, "Experiment: rows x scenarios (with --dataroot: "
                                        "configs/experiments/closedloop_logs.yaml by default)")
                            ->capture_default_str()
                            ->check(CLI::ExistingFile);
  sub->add_option("--out", args->out, "Results folder (a rerun resumes)")->capture_default_str();
  CLI::Option* scenario = sub->add_option("--scenario", args->selection.scenario, "Run this scenario file only")->check(CLI::ExistingFile);
  sub->add_option("--row", args->selection.row, "Run the row with this label only");
  CLI::Option* cache = sub->add_option("--expert-cache", args->selection.expert_cache,
                                       "Keep the scenarios' expert runs in this folder and reuse them (shared by concurrent runs)");
  CLI::Option* seed = sub->add_option("--seed", args->seed, "Run the scenarios with this seed instead of their own");
  sub->add_option("--dataroot", args->selection.dataroot,
                  "Drive the logged scenes of this nuScenes-layout dataroot instead of the scenarios (nuPlan's "
                  "non-reactive closed loop; configs/experiments/pdms_logs.yaml for NAVSIM's PDMS)")
      ->check(CLI::ExistingDirectory)
      ->excludes(scenario)
      ->excludes(seed)
      ->excludes(cache);
  sub->add_option("--version", args->selection.version, "With --dataroot: the table version (default: the experiment's logs.version)");
  sub->add_option("--split", args->selection.split, "With --dataroot: the split of splits.yaml, or all (default: logs.split)");
  sub->add_option("--rank-against", args->selection.rank_against,
                  "Another closed-loop run's summary.json: its rows' scores ranked against this run's (e.g. PDMS vs the "
                  "closed loop on the same logs)")
      ->check(CLI::ExistingFile);
  sub->add_option("--open-loop-summary", args->selection.open_loop_summary,
                  "An open-loop summary.json whose rows are ranked against the closed loop (overrides the experiment)")
      ->check(CLI::ExistingFile);
  return {sub, [args, seed, config] {
            if (seed->count() > 0) args->selection.seed = args->seed;
            if (!args->selection.dataroot.empty() && config->count() == 0) {
              args->config = "configs/experiments/closedloop_logs.yaml";
            }
            return runClosedLoopCommand(*args);
          }};
}

}  // namespace occloop::apps
