// occloop learn-weights --config ...: fits the sampling planner's cost weights to the logged expert
// trajectories of a training split (ST-P3's max-margin objective), writes the planner config with
// the learned weights, and compares hand-set and learned weights in the open loop on the
// validation split for the chosen rows of an experiment.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <iostream>
#include <memory>

#include "apps/commands.hpp"
#include "apps/dataset_args.hpp"
#include "core/formats/file_lock.hpp"
#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "planning/learn/cost_weight_learning.hpp"
#include "planning/planners/planner_config.hpp"
#include "sim/openloop/log_samples.hpp"
#include "sim/openloop/openloop_experiment.hpp"
#include "sim/pipeline/run_info.hpp"

namespace occloop::apps {
namespace fs = std::filesystem;
namespace {

struct LearnWeightsConfig {
  LogInputs inputs;
  std::string train_split = "synth_train";
  int max_train_samples = 300;
  WeightLearningParams learning;
  std::string evaluation = "compare.yaml";  // an experiment, relative to this file's folder or the working directory
  std::vector<std::string> evaluation_rows;
  template <class A>
  void visit(A& a) {
    inputs.visit(a);
    a("train_split", train_split);
    a("max_train_samples", max_train_samples, Domain::closed(0, 100000000));
    a("learning", learning);
    a("evaluation", evaluation);
    a("evaluation_rows", evaluation_rows);
  }
};

struct LearnWeightsArgs {
  std::string config = "configs/experiments/learn_weights.yaml";
  DatasetArgs dataset;
  std::string out = "results/learn_weights";
};

int runLearnWeights(const LearnWeightsArgs& args) {
  const auto cfg = loadYamlFile<LearnWeightsConfig>(args.config);
  const fs::path dataroot = resolveDataroot(args.dataset);
  const fs::path out = args.out;
  const OutputFolderLock lock(out, "learn-weights");
  saveYamlFile(toYaml(cfg), out / "config.resolved.yaml");
  writeRunInfo(out, "learn-weights");

  // Examples: the planner's candidates and the expert on the training split.
  requireVersionFolder(dataroot, cfg.inputs.version, args.config);
  const auto ds = nuscenes::Dataset::load(dataroot, cfg.inputs.version);
  const std::string& planner_file = cfg.inputs.pipeline.planner;
  const PlanningStack stack(cfg.inputs.pipeline, LoopProvides{/*route_centreline=*/false}, logHorizon(cfg.inputs.samples),
                            args.config + ": samples.future (the log's key frames, 0.5 s apart)");
  if (!stack.available()) throw std::invalid_argument("learn-weights: the pipeline cannot run here: " + stack.missing());
  const auto* planner = dynamic_cast<const SamplingPlanner*>(&stack.planner());
  if (!planner) throw ConfigError(planner_file + ": learn-weights needs a sampling planner");
  const std::vector<std::string> terms = planner->termNames();
  for (const auto& f : cfg.learning.fixed_terms) {  // before the examples are built: a typo costs nothing
    if (std::find(terms.begin(), terms.end(), f) == terms.end()) {
      throw ConfigError(fmt::format("{}: learning.fixed_terms names '{}', not a cost term of {} (its terms: {})", args.config, f,
                                    planner_file, fmt::join(terms, ", ")));
    }
  }
  std::vector<WeightLearningExample> examples;
  forEachSplitInput(ds, dataroot, cfg.inputs, stack, cfg.train_split, cfg.max_train_samples, SampleCut::Spread,
                    [&](const OpenLoopSample& s, const PlanningInput& input) {
                      examples.push_back(makeWeightLearningExample(*planner, input, s.gt_future));
                    });
  std::vector<double> initial;
  for (const auto& c : planner->params().costs) initial.push_back(c.weight);
  const LearnedWeights learned = learnCostWeights(examples, terms, initial, cfg.learning);

  // The planner config with the learned weights.
  YAML::Node planner_yaml = YAML::Clone(loadPlannerYaml(planner_file));
  YAML::Node params = planner_yaml["params"];
  std::string table = "| term | hand-set | learned |\n|---|---|---|\n";
  for (std::size_t t = 0; t < terms.size(); ++t) {
    applyPlannerOverride(params, "costs." + terms[t] + ".weight", fmt::format("{:.6g}", learned.weights[t]), planner_file);
    table += fmt::format("| {} | {:g} | {:.4g} |\n", terms[t], initial[t], learned.weights[t]);
  }
  const fs::path learned_file = out / "planner_learned.yaml";
  saveYamlFile(planner_yaml, learned_file);
  table += fmt::format("\n{} training examples; objective {:.4f} -> {:.4f}; the expert beats every candidate in {:.1f} % "
                       "of the examples under the learned weights.\n",
                       examples.size(), learned.initial_objective, learned.final_objective, 100 * learned.expert_is_argmin);
  std::cout << table;

  // Hand-set vs learned in the open loop: the experiment's rows twice.
  fs::path experiment = cfg.evaluation;
  if (!fs::exists(experiment)) experiment = fs::path(args.config).parent_path() / cfg.evaluation;
  auto exp = loadYamlFile<OpenLoopConfig>(experiment);
  std::vector<RowConfig> rows;
  for (const auto& row : exp.rows) {
    if (std::find(cfg.evaluation_rows.begin(), cfg.evaluation_rows.end(), rowLabel(row)) == cfg.evaluation_rows.end()) continue;
    RowConfig hand = row, fit = row;
    hand.name += ", hand-set weights";
    hand.pipeline.planner = planner_file;
    fit.name += ", learned weights";
    fit.pipeline.planner = learned_file.string();
    rows.push_back(hand);
    rows.push_back(fit);
  }
  if (rows.empty()) throw ConfigError(args.config + ": evaluation_rows names no row of " + experiment.string());
  exp.rows = rows;
  exp.report.compare.clear();
  exp.sections.clear();  // captions of the full experiment's rows
  exp.paired.clear();    // and its pairs: here every row is measured against the first
  const auto summary = runOpenLoop(exp, dataroot, out / "openloop");
  const std::string md = "# Learned cost weights\n\n" + table + "\n" + summaryMarkdown(summary);
  writeFileAtomically(out / "summary.md", md);
  std::cout << "\n" << summaryMarkdown(summary);
  std::cout << "\nwritten: " << out.string() << "/{summary.md, planner_learned.yaml, openloop/}\n";
  return 0;
}

}  // namespace

Command addLearnWeightsCommand(CLI::App& app) {
  auto args = std::make_shared<LearnWeightsArgs>();
  CLI::App* sub = app.add_subcommand("learn-weights", "Fit cost weights to the logs (max-margin); compare hand-set and learned");
  sub->add_option("--config", args->config, "Config")->capture_default_str()->check(CLI::ExistingFile);
  addDatasetOptions(sub, args->dataset);
  sub->add_option("--out", args->out, "Results folder")->capture_default_str();
  return {sub, [args] { return runLearnWeights(*args); }};
}

}  // namespace occloop::apps
