#pragma once
// Cost-function ablations (`occloop sweep`): variants of the rows' planner configs, each run as an
// experiment of its own, then one table with a row per (variant, row) and a plot. The experiment is
// an open-loop one (variants x rows x samples: L2 and collision, plotted collision against L2) or a
// closed-loop one, told by its `scenarios` (variants x rows x scenarios: score, progress, at-fault
// collisions, plotted at-fault rate against score).
//
//   experiment: configs/experiments/compare.yaml   # rows and sample (or scenario) settings come from here
//   rows: ["Bbox GT", "Occupancy GT (full)"]        # the experiment's rows (by label) each variant runs
//   max_samples: 0
//   grid:                                          # every combination of these values...
//     normalization.strategy: [none, max, density, rank]
//   list:                                          # ...and these variants
//     - {name: "safety x2", set: {costs.safety.weight: 2.0}}
//
// A key is a dotted path into the planner's `params` (applyPlannerOverride: e.g. `refiner.name`,
// `sampler.stp3.seed`, `costs.<term>.<field>`). Values are YAML scalars. Every variant's resolved planner and experiment files are written
// beside its results, so each row of the table can be rerun on its own.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "sim/openloop/openloop_experiment.hpp"

namespace occloop {

struct SweepVariantConfig {
  std::string name;
  std::map<std::string, std::string> set;
  template <class A>
  void visit(A& a) {
    a("name", name);
    a.required("set", set);
  }
};

// The most variants one sweep may expand to (each is a run folder of its own): a grid whose
// value lists multiply past it is refused, naming the keys and the product, before any is made.
inline constexpr std::size_t kMaxSweepVariants = 10000;

struct SweepConfig {
  std::string experiment = "configs/experiments/compare.yaml";
  std::vector<std::string> rows;  // empty: all rows of the experiment that have a planner file
  int max_samples = 0;  // open loop only
  std::map<std::string, std::vector<std::string>> grid;
  std::vector<SweepVariantConfig> list;
  // Closed loop only: run every scenario with this seed instead of its own (`closedloop --seed`),
  // so that weights tuned on some seeds can be reported on others; empty: the scenarios' own.
  std::optional<std::uint64_t> scenario_seed;
  template <class A>
  void visit(A& a) {
    a("experiment", experiment);
    a("scenario_seed", scenario_seed);
    a("rows", rows);
    a("max_samples", max_samples, Domain::closed(0, 100000000));
    a("grid", grid);
    a("list", list);
  }
};

struct SweepVariant {
  std::string name, slug;
  std::map<std::string, std::string> set;
  std::filesystem::path dir, experiment_file;
  bool closed_loop = false;  // run with `occloop closedloop`, else `occloop openloop`
};

// Throws ConfigError (prefixed by source) when the grid's value lists times the list exceed
// kMaxSweepVariants, naming each grid key's count and the product.
void checkSweepSize(const SweepConfig& config, const std::string& source);

// True for a closed-loop experiment file (it lists `scenarios`).
bool isClosedLoopExperiment(const std::filesystem::path& experiment);

// Expands the grid and the list, writes <out>/<slug>/{experiment.yaml, planner_<row>.yaml} and
// returns the variants in order. Throws ConfigError for a key that names nothing, and for
// `max_samples` with a closed-loop experiment.
std::vector<SweepVariant> prepareSweep(const SweepConfig& config, const std::filesystem::path& config_dir,
                                       const std::filesystem::path& out);

// Reads every variant's summary.json and writes <out>/sweep.md, sweep.json and sweep.png (open
// loop: occupancy-based collision at 3 s against L2 at 3 s; closed loop: the share of episodes
// with an at-fault collision against the score; a point per variant and row).
std::string summarizeSweep(const std::vector<SweepVariant>& variants, const std::filesystem::path& out);

}  // namespace occloop
