// occloop train-gru --config ...: trains the planning core's GRU refiner on the training split of a
// dataroot (the planner's argmin as input, the logged future as target), reports the validation
// loss per epoch, and the open-loop L2 of GRU-refined against argmin trajectories on the
// validation split.

#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/commands.hpp"
#include "apps/dataset_args.hpp"
#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "core/log/log.hpp"
#include "planning/gru/gru_refiner.hpp"
#include "planning/metrics/open_loop_metrics.hpp"
#include "sim/openloop/log_samples.hpp"
#include "sim/pipeline/run_info.hpp"

namespace occloop::apps {
namespace fs = std::filesystem;

namespace {

struct TrainGruConfig {
  LogInputs inputs;
  std::string train_split = "synth_train", val_split = "synth_val";
  GruRefinerParams model;
  GruTrainerParams training;
  int epochs = 25;
  int max_train_samples = 0, max_val_samples = 0;
  template <class A>
  void visit(A& a) {
    inputs.visit(a);
    a("train_split", train_split);
    a("val_split", val_split);
    a("model", model);
    a("training", training);
    a("epochs", epochs);
    a("max_train_samples", max_train_samples);
    a("max_val_samples", max_val_samples);
  }
};

struct TrainGruArgs {
  std::string config = "configs/experiments/train_gru.yaml";
  DatasetArgs dataset;
  std::string out = "results/train_gru";
};


// The GRU's samples of one split, and what the L2 needs: the argmin and the expert per sample.
struct SplitData {
  std::vector<GruSample> samples;
  std::vector<Trajectory> selected, expert;
  std::vector<SE3> ego_from_lidar;
};

SplitData buildSplit(const TrainGruConfig& cfg, const nuscenes::Dataset& ds, const PlanningStack& stack,
                     const std::string& split, int max_samples, const fs::path& dataroot) {
  SplitData out;
  forEachSplitInput(ds, dataroot, cfg.inputs, stack, split, max_samples, SampleCut::First,
                    [&](const OpenLoopSample& s, const PlanningInput& input) {
                      const Plan plan = stack.plan(input);
                      out.samples.push_back(makeGruSample(input, plan.selected, s.gt_future, cfg.model));
                      out.selected.push_back(plan.selected);
                      out.expert.push_back(s.gt_future);
                      out.ego_from_lidar.push_back(s.observation.ego_from_lidar);
                    });
  return out;
}

// Mean L2 at 1/2/3 s (stp3 convention: LiDAR-origin tracks, averaged over the steps).
std::array<double, 3> meanL2(const SplitData& d, const std::vector<Trajectory>& plans) {
  std::array<double, 3> sum{};
  const std::vector<std::vector<float>> empty(6, std::vector<float>(static_cast<std::size_t>(BevGridSpec::stp3().numCells()), 0.f));
  for (std::size_t i = 0; i < plans.size(); ++i) {
    OpenLoopMetricInput in;
    in.plan = plans[i];
    in.gt = d.expert[i];
    in.ego_from_lidar = d.ego_from_lidar[i];
    in.obstacles = empty;
    const StepMetrics m = stepMetrics(in, "stp3");
    for (int h = 0; h < 3; ++h) sum[h] += l2At(m, h + 1.0, "stp3");
  }
  for (auto& v : sum) v /= std::max<std::size_t>(1, plans.size());
  return sum;
}

int runTrainGru(const TrainGruArgs& args) {
  const auto cfg = loadYamlFile<TrainGruConfig>(args.config);
  const fs::path dataroot = resolveDataroot(args.dataset);
  const fs::path out = args.out;
  fs::create_directories(out);
  saveYamlFile(toYaml(cfg), out / "config.resolved.yaml");
  writeRunInfo(out, "train-gru");
  const auto t0 = std::chrono::steady_clock::now();
  const auto ds = nuscenes::Dataset::load(dataroot, cfg.inputs.version);
  const PlanningStack stack(cfg.inputs.pipeline, LoopProvides{/*route_centreline=*/false});
  const SplitData train = buildSplit(cfg, ds, stack, cfg.train_split, cfg.max_train_samples, dataroot);
  const SplitData val = buildSplit(cfg, ds, stack, cfg.val_split, cfg.max_val_samples, dataroot);
  if (train.samples.empty() || val.samples.empty()) throw std::runtime_error("train-gru: a split has no samples");
  std::cout << fmt::format("train-gru: {} training and {} validation samples ({:.0f} s to build)\n", train.samples.size(),
                           val.samples.size(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  GruTrainer trainer(cfg.model, cfg.training);
  // Epochs are appended as they finish; the best validation loss's weights are kept.
  std::ofstream epochs(out / "epochs.jsonl");
  const double initial = trainer.evaluate(val.samples);
  std::cout << fmt::format("epoch  0: val loss {:.4f}\n", initial);
  epochs << nlohmann::json({{"epoch", 0}, {"val_loss", initial}}).dump() << "\n" << std::flush;
  double best = initial;
  for (int e = 1; e <= cfg.epochs; ++e) {
    const double train_loss = trainer.epoch(train.samples);
    const double val_loss = trainer.evaluate(val.samples);
    std::cout << fmt::format("epoch {:2d}: train loss {:.4f}, val loss {:.4f}\n", e, train_loss, val_loss) << std::flush;
    epochs << nlohmann::json({{"epoch", e}, {"train_loss", train_loss}, {"val_loss", val_loss}}).dump() << "\n" << std::flush;
    if (val_loss < best) {
      best = val_loss;
      trainer.save(out / "gru.pt");
    }
  }
  // The open-loop L2 of the refined trajectories vs the argmin, on the validation split, with the
  // last epoch's weights.
  const auto refined_points = trainer.predict(val.samples);
  std::vector<Trajectory> refined;
  for (std::size_t i = 0; i < refined_points.size(); ++i) {
    Trajectory t = val.selected[i];
    for (std::size_t k = 0; k < t.points.size() && k < refined_points[i].size(); ++k) {
      t.points[k].x = refined_points[i][k].x();
      t.points[k].y = refined_points[i][k].y();
    }
    refined.push_back(t);
  }
  const auto l2_argmin = meanL2(val, val.selected), l2_gru = meanL2(val, refined);
  std::string md = fmt::format(
      "| trajectories (validation, {} samples) | L2 1s | L2 2s | L2 3s |\n|---|---|---|---|\n"
      "| argmin (the planner) | {:.2f} | {:.2f} | {:.2f} |\n| GRU-refined | {:.2f} | {:.2f} | {:.2f} |\n\n"
      "L2 with the last epoch's weights. Validation loss (SmoothL1 to the expert, scaled metres): {:.4f} "
      "before training, best {:.4f} (epochs.jsonl); the best epoch's weights in gru.pt (+ gru.pt.yaml).\n",
      val.samples.size(), l2_argmin[0], l2_argmin[1], l2_argmin[2], l2_gru[0], l2_gru[1], l2_gru[2], initial, best);
  writeFileAtomically(out / "summary.md", md);
  std::cout << "\n" << md;
  std::cout << fmt::format("\ntrain-gru: {:.0f} s in all; written: {}/{{epochs.jsonl, gru.pt, summary.md, config.resolved.yaml}}\n",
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
