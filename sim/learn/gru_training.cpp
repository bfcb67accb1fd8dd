#include "sim/learn/gru_training.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <utility>

#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "planning/metrics/open_loop_metrics.hpp"
#include "planning/planners/planner_config.hpp"
#include "sim/openloop/sample_builder.hpp"
#include "sim/pipeline/planning_stack.hpp"

namespace occloop {
namespace fs = std::filesystem;

namespace {

// The GRU's samples of one split, and what the L2 needs: the argmin and the expert per sample.
struct SplitData {
  std::vector<GruSample> samples;
  std::vector<CostVolumeExample> volume;  // with cost_volume.train
  std::vector<Trajectory> selected, expert;
  std::vector<SE3> ego_from_lidar;
  std::vector<std::string> scene;
  void add(const SplitData& from, std::size_t i) {
    samples.push_back(from.samples[i]);
    if (!from.volume.empty()) volume.push_back(from.volume[i]);
    selected.push_back(from.selected[i]);
    expert.push_back(from.expert[i]);
    ego_from_lidar.push_back(from.ego_from_lidar[i]);
    scene.push_back(from.scene[i]);
  }
};

// The samples of `d` from the scenes in `held_out` (second) and from the others (first).
std::pair<SplitData, SplitData> partition(const SplitData& d, const std::set<std::string>& held_out) {
  std::pair<SplitData, SplitData> out;
  for (std::size_t i = 0; i < d.samples.size(); ++i) (held_out.count(d.scene[i]) ? out.second : out.first).add(d, i);
  return out;
}

SplitData buildSplit(const TrainGruConfig& cfg, const LogInputs& inputs, const nuscenes::Dataset& ds,
                     const PlanningStack& stack, const std::string& split, int max_samples, const fs::path& dataroot) {
  SplitData out;
  const auto* sampling = dynamic_cast<const SamplingPlanner*>(&stack.planner());
  if (cfg.cost_volume.train && !sampling) {
    throw ConfigError("train-gru: cost_volume.train needs a sampling planner, not '" + stack.planner().name() + "'");
  }
  forEachSplitInput(ds, dataroot, inputs, stack, split, max_samples, SampleCut::First,
                    [&](const OpenLoopSample& s, const PlanningInput& input) {
                      const Plan plan = stack.plan(input);
                      if (cfg.cost_volume.train) {
                        out.volume.push_back(makeCostVolumeExample(*sampling, input, plan, s.gt_future, cfg.cost_volume.model));
                      }
                      out.samples.push_back(makeGruSample(input, plan.selected, s.gt_future, cfg.model));
                      out.selected.push_back(plan.selected);
                      out.expert.push_back(s.gt_future);
                      out.ego_from_lidar.push_back(s.observation.ego_from_lidar);
                      out.scene.push_back(s.observation.scene);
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

// The epochs of a GruTrainer or a CostVolumeTrainer on `samples_of` each split, appended to `log`
// as they finish; the weights of the lowest selection loss go to `checkpoint`. Returns that epoch
// (0: the untrained weights) and its selection loss.
template <class Trainer, class Samples>
std::pair<int, double> trainEpochs(Trainer& trainer, int epochs, Samples samples_of, const SplitData& train,
                                   const SplitData& select, const SplitData& val, const fs::path& log,
                                   const fs::path& checkpoint) {
  std::ofstream lines(log);
  const auto report = [&](int e, double train_loss) {
    const double select_loss = trainer.evaluate(samples_of(select)), val_loss = trainer.evaluate(samples_of(val));
    nlohmann::json line = {{"epoch", e}, {"selection_loss", select_loss}, {"val_loss", val_loss}};
    if (e > 0) line["train_loss"] = train_loss;
    lines << line.dump() << "\n" << std::flush;
    std::cout << fmt::format("{} epoch {:2d}: train loss {}, selection loss {:.4f}, val loss {:.4f} (reported, not used)\n",
                             checkpoint.stem().string(), e, e > 0 ? fmt::format("{:.4f}", train_loss) : std::string("-"),
                             select_loss, val_loss)
              << std::flush;
    return select_loss;
  };
  std::pair<int, double> best{0, report(0, 0.0)};
  trainer.save(checkpoint);
  for (int e = 1; e <= epochs; ++e) {
    const double select_loss = report(e, trainer.epoch(samples_of(train)));
    if (select_loss < best.second) {
      best = {e, select_loss};
      trainer.save(checkpoint);
    }
  }
  return best;
}

const std::vector<GruSample>& gruSamples(const SplitData& d) { return d.samples; }
const std::vector<CostVolumeExample>& volumeExamples(const SplitData& d) { return d.volume; }

// The refined trajectories of a split's samples with the trainer's current weights.
std::vector<Trajectory> refinedTrajectories(GruTrainer& trainer, const SplitData& d) {
  const auto points = trainer.predict(d.samples);
  std::vector<Trajectory> refined;
  for (std::size_t i = 0; i < points.size(); ++i) {
    Trajectory t = d.selected[i];
    for (std::size_t k = 0; k < t.points.size() && k < points[i].size(); ++k) {
      t.points[k].x = points[i][k].x();
      t.points[k].y = points[i][k].y();
    }
    refined.push_back(t);
  }
  return refined;
}

// The planner of `pipeline` with the trained parts: the GRU of `gru` as its refiner (unless empty),
// the learned cost volume of `volume` as its `learned_volume` term (unless empty). What a row names
// to use the trained model (planner: <out>/planner.yaml).
void writeTrainedPlanner(const PipelineConfig& pipeline, const fs::path& gru, const fs::path& volume,
                         const fs::path& file) {
  YAML::Node planner = YAML::Clone(loadPlannerYaml(pipeline.planner));
  if (!planner["params"] || planner["params"].IsNull()) planner["params"] = YAML::Node(YAML::NodeType::Map);
  YAML::Node params = planner["params"];
  if (!gru.empty()) {
    applyPlannerOverride(params, "refiner.name", "gru", pipeline.planner);
    applyPlannerOverride(params, "refiner.checkpoint", gru.string(), pipeline.planner);
  }
  if (!volume.empty()) {
    if (!params["costs"]) params["costs"] = toYaml(defaultCostTerms());
    const VolumeTermParams term;
    YAML::Node spec;
    spec["name"] = "learned_volume";
    spec["weight"] = 1.0;
    spec["clamp"] = term.clamp;
    spec["params"]["factor"] = term.factor;
    spec["params"]["volume_clamp"] = term.volume_clamp;
    params["costs"].push_back(spec);
    applyPlannerOverride(params, "cost_volume.name", "learned", pipeline.planner);
    applyPlannerOverride(params, "cost_volume.checkpoint", volume.string(), pipeline.planner);
  }
  saveYamlFile(planner, file);
}

// Trains the learned cost volume into out/cost_volume.pt (volume_epochs.jsonl) and replaces every
// split's selected trajectories by the argmin that includes it (what the GRU then refines).
// Returns the kept epoch.
int trainCostVolume(const TrainGruConfig& cfg, SplitData& train, SplitData& select, SplitData& val, const fs::path& out) {
  CostVolumeTrainer trainer(cfg.cost_volume.model, cfg.cost_volume.training);
  const auto [epoch, loss] = trainEpochs(trainer, cfg.cost_volume.epochs, volumeExamples, train, select, val,
                                         out / "volume_epochs.jsonl", out / "cost_volume.pt");
  trainer.restore(out / "cost_volume.pt");
  std::cout << fmt::format("cost volume: epoch {} of {} kept (selection loss {:.4f})\n", epoch, cfg.cost_volume.epochs, loss);
  for (SplitData* d : {&train, &select, &val}) {
    d->selected = trainer.select(d->volume);
    for (std::size_t i = 0; i < d->samples.size(); ++i) d->samples[i].selected = d->selected[i];
  }
  return epoch;
}

std::string modelSummary(const TrainedModel& m, const TrainGruConfig& cfg, double best_loss, std::size_t selection,
                         std::size_t held_out) {
  std::string md = fmt::format(
      "| trajectories (validation, {} samples) | L2 1s | L2 2s | L2 3s |\n|---|---|---|---|\n"
      "| argmin (the planner) | {:.2f} | {:.2f} | {:.2f} |\n",
      m.samples, m.l2_argmin[0], m.l2_argmin[1], m.l2_argmin[2]);
  if (m.volume_epoch >= 0) {
    md += fmt::format("| argmin with the learned cost volume | {:.2f} | {:.2f} | {:.2f} |\n", m.l2_volume[0], m.l2_volume[1],
                      m.l2_volume[2]);
  }
  md += fmt::format(
      "| GRU-refined | {:.2f} | {:.2f} | {:.2f} |\n\n"
      "GRU-refined with gru.pt's weights: epoch {} of {}, the lowest loss (SmoothL1 to the expert, scaled metres: {:.4f}) "
      "on {} selection samples from the {} scenes of {} held out of training; the validation split chose nothing "
      "(its loss per epoch in epochs.jsonl). planner.yaml: the planner with this GRU as its refiner.\n",
      m.l2_gru[0], m.l2_gru[1], m.l2_gru[2], m.epoch, cfg.epochs, best_loss, selection, held_out, cfg.train_split);
  if (m.volume_epoch >= 0) {
    md += fmt::format(
        "\nLearned cost volume (cost_volume.pt, loss {}): epoch {} of {}, chosen on the same held-out scenes "
        "(volume_epochs.jsonl); the GRU refines the argmin that includes it. planner.yaml has both, "
        "planner_argmin.yaml the volume without the GRU.\n",
        cfg.cost_volume.training.loss, m.volume_epoch, cfg.cost_volume.epochs);
  }
  return md;
}

}  // namespace

TrainedModel trainGruModel(const TrainGruConfig& cfg, const std::string& name, const PipelineConfig& pipeline,
                           const nuscenes::Dataset& ds, const fs::path& dataroot, const std::set<std::string>& held_out,
                           const fs::path& out) {
  const auto t0 = std::chrono::steady_clock::now();
  fs::create_directories(out);
  LogInputs inputs = cfg.inputs;
  inputs.pipeline = pipeline;
  const PlanningStack stack(pipeline, LoopProvides{/*route_centreline=*/false}, logHorizon(inputs.samples),
                            "samples.future (the log's key frames, 0.5 s apart)");
  LogInputs val_inputs = inputs;
  if (!cfg.train_occupancy_index.empty()) inputs.samples.occupancy_index = cfg.train_occupancy_index;
  if (!cfg.val_occupancy_index.empty()) val_inputs.samples.occupancy_index = cfg.val_occupancy_index;
  if (!stack.readsOccupancy()) {  // loading volumes a box row never reads doubles its build time
    inputs.samples.occupancy_index.clear();
    val_inputs.samples.occupancy_index.clear();
  }
  auto [train, select] =
      partition(buildSplit(cfg, inputs, ds, stack, cfg.train_split, cfg.max_train_samples, dataroot), held_out);
  SplitData val = buildSplit(cfg, val_inputs, ds, stack, cfg.val_split, cfg.max_val_samples, dataroot);
  if (train.samples.empty() || select.samples.empty() || val.samples.empty()) {
    throw ConfigError(fmt::format(
        "train-gru: {}: no samples to {}: {} training and {} selection samples in train_split '{}' (held out: {}), {} "
        "in val_split '{}'. A sample needs samples.past + samples.future = {} key frames of its scene around it, "
        "and max_train_samples / max_val_samples keep the first ones",
        name, train.samples.empty() ? "train on" : select.samples.empty() ? "select with" : "validate on",
        train.samples.size(), select.samples.size(), cfg.train_split, fmt::join(held_out, ", "), val.samples.size(),
        cfg.val_split, cfg.inputs.samples.past + cfg.inputs.samples.future));
  }
  std::cout << fmt::format("train-gru: {}: {} training, {} selection and {} validation samples ({:.0f} s to build)\n", name,
                           train.samples.size(), select.samples.size(), val.samples.size(),
                           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  TrainedModel m{name, 0, static_cast<int>(val.samples.size()), -1, meanL2(val, val.selected), {}, {}};
  if (cfg.cost_volume.train) {
    m.volume_epoch = trainCostVolume(cfg, train, select, val, out);
    m.l2_volume = meanL2(val, val.selected);
    writeTrainedPlanner(pipeline, "", out / "cost_volume.pt", out / "planner_argmin.yaml");
  }
  GruTrainer trainer(cfg.model, cfg.training);
  const auto [best_epoch, best_loss] =
      trainEpochs(trainer, cfg.epochs, gruSamples, train, select, val, out / "epochs.jsonl", out / "gru.pt");
  trainer.restore(out / "gru.pt");  // the kept epoch's weights: the L2 below is gru.pt's
  writeTrainedPlanner(pipeline, out / "gru.pt", cfg.cost_volume.train ? out / "cost_volume.pt" : fs::path(),
                      out / "planner.yaml");
  m.epoch = best_epoch;
  m.l2_gru = meanL2(val, refinedTrajectories(trainer, val));
  const std::string md = modelSummary(m, cfg, best_loss, select.samples.size(), held_out.size());
  writeFileAtomically(out / "summary.md", md);
  std::cout << "\n" << md << "\n";
  return m;
}

std::vector<RowConfig> gruModelsOf(const TrainGruConfig& cfg, const std::string& config_file) {
  if (cfg.rows.empty()) return {RowConfig{"", cfg.inputs.pipeline}};
  if (emitYaml(toYaml(cfg.inputs.pipeline)) != emitYaml(toYaml(PipelineConfig{}))) {
    throw ConfigError(config_file + ": give the pipeline (source, rasterizer, planner, ...) in `rows` or beside them, not both");
  }
  rowLabels(cfg.rows, config_file);  // distinct labels
  return cfg.rows;
}


}  // namespace occloop
