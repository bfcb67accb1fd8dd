// occloop train-gru --config ...: trains the planning core's GRU refiner on the training split of a
// dataroot, one model per row (sim/learn/gru_training.hpp), and writes the table of all.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <set>

#include "apps/commands.hpp"
#include "apps/dataset_args.hpp"
#include "core/formats/file_lock.hpp"
#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "core/log/log.hpp"
#include "sim/learn/gru_training.hpp"
#include "sim/pipeline/run_info.hpp"

namespace occloop::apps {
namespace fs = std::filesystem;

namespace {

struct TrainGruArgs {
  std::string config = "configs/experiments/train_gru.yaml";
  DatasetArgs dataset;
  std::string out = "results/train_gru";
};

int runTrainGru(const TrainGruArgs& args) {
  const auto cfg = loadYamlFile<TrainGruConfig>(args.config);
  const std::vector<RowConfig> models = gruModelsOf(cfg, args.config);
  const fs::path dataroot = resolveDataroot(args.dataset);
  const fs::path out = args.out;
  const OutputFolderLock lock(out, "train-gru");
  saveYamlFile(toYaml(cfg), out / "config.resolved.yaml");
  writeRunInfo(out, "train-gru");
  const auto t0 = std::chrono::steady_clock::now();
  requireVersionFolder(dataroot, cfg.inputs.version, args.config);
  const auto ds = nuscenes::Dataset::load(dataroot, cfg.inputs.version);
  std::vector<std::string> train_scenes;
  try {
    train_scenes = splitSceneNames(ds, dataroot, cfg.train_split);
  } catch (const ConfigError& e) {
    throw ConfigError(args.config + ": key 'train_split': " + e.what());
  }
  if (train_scenes.size() < 2) {
    throw ConfigError(fmt::format("{}: train_split '{}' of {} has {} scene(s); selection_fraction holds scenes out of "
                                  "it to choose the epoch, so it needs at least two",
                                  args.config, cfg.train_split, dataroot.string(), train_scenes.size()));
  }
  const std::set<std::string> held_out = selectionScenes(train_scenes, cfg.selection_fraction);
  std::cout << fmt::format("train-gru: {} scenes of {} held out to choose the epoch: {}\n", held_out.size(), cfg.train_split,
                           fmt::join(held_out, ", "));
  const bool volume = cfg.cost_volume.train;
  std::string table = std::string("| model | epoch kept | L2 1s argmin | L2 2s | L2 3s |") +
                      (volume ? " L2 1s argmin + learned volume | L2 2s | L2 3s |" : "") +
                      " L2 1s GRU-refined | L2 2s | L2 3s |\n|---|---|---|---|---|" + (volume ? "---|---|---|" : "") +
                      "---|---|---|\n";
  for (const auto& row : models) {
    const std::string label = row.name.empty() ? "model" : rowLabel(row);
    const fs::path dir = row.name.empty() ? out : out / fileSafeName(label);
    TrainedModel m;
    try {
      m = trainGruModel(cfg, label, row.pipeline, ds, dataroot, held_out, dir);
    } catch (const ConfigError& e) {  // found while building the samples: name the config
      throw ConfigError(args.config + ": " + e.what());
    } catch (const std::invalid_argument& e) {  // e.g. model.steps unlike the planner's steps
      throw ConfigError(args.config + ": " + label + ": " + e.what());
    }
    table += fmt::format("| {} | {} | {:.2f} | {:.2f} | {:.2f} |", label, m.epoch, m.l2_argmin[0], m.l2_argmin[1], m.l2_argmin[2]);
    if (volume) table += fmt::format(" {:.2f} | {:.2f} | {:.2f} |", m.l2_volume[0], m.l2_volume[1], m.l2_volume[2]);
    table += fmt::format(" {:.2f} | {:.2f} | {:.2f} |\n", m.l2_gru[0], m.l2_gru[1], m.l2_gru[2]);
  }
  if (!models.front().name.empty()) {
    const std::string md = "# GRU refiners, one per representation\n\n" + table +
                           "\nL2 (stp3 convention) on the validation split; each model's epoch chosen on the held-out "
                           "training scenes; <row>/planner.yaml is the planner with that GRU.\n";
    writeFileAtomically(out / "summary.md", md);
    std::cout << md;
  }
  std::cout << fmt::format("\ntrain-gru: {:.0f} s in all; written: {}/\n",
                           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), out.string());
  return 0;
}

}  // namespace

Command addTrainGruCommand(CLI::App& app) {
  auto args = std::make_shared<TrainGruArgs>();
  CLI::App* sub = app.add_subcommand("train-gru", "Train the GRU refiner on logs; report val loss and L2 vs the argmin");
  sub->add_option("--config", args->config, "Training config")->capture_default_str()->check(CLI::ExistingFile);
  addDatasetOptions(sub, args->dataset);
  sub->add_option("--out", args->out, "Results folder")->capture_default_str();
  return {sub, [args] { return runTrainGru(*args); }};
}

}  // namespace occloop::apps
