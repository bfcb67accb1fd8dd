#pragma once
// Training the planning core's GRU refiner (and ST-P3's learned cost volume) on logs, the library
// side of `occloop train-gru`: the planner's argmin on each sample of a split as input, the
// logged future as target. The epoch kept (gru.pt) is chosen by the loss on scenes held out of the
// training split (selectionScenes), never on the validation split, whose loss per epoch is
// reported and whose open-loop L2 of GRU-refined against argmin trajectories, with the kept
// epoch's weights, is the summary.

#include <array>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "core/formats/nuscenes/dataset.hpp"
#include "planning/gru/gru_refiner.hpp"
#include "planning/gru/learned_cost_volume.hpp"
#include "sim/openloop/log_samples.hpp"
#include "sim/pipeline/pipeline_config.hpp"

namespace occloop {

// ST-P3's learned cost volume, trained (max-margin) on each row's BEV stack before its GRU; the GRU
// then refines the argmin that includes the volume, and the row's planner.yaml has both.
struct CostVolumeTraining {
  bool train = false;
  int epochs = 3;
  LearnedCostVolumeParams model;
  CostVolumeTrainerParams training;
  template <class A>
  void visit(A& a) {
    a("train", train);
    a("epochs", epochs, Domain::closed(1, 100000));
    a("model", model);
    a("training", training);
  }
};

struct TrainGruConfig {
  LogInputs inputs;  // without `rows`: the pipeline of the one model, its keys flat beside the others
  // One GRU per row, each on its own BEV stack, into <out>/<row>/ (the pipeline keys then stay unset).
  std::vector<RowConfig> rows;
  std::string train_split = "synth_train", val_split = "synth_val";
  // Occupancy indices per split (occupancy sources; empty: samples.occupancy_index for both).
  std::string train_occupancy_index, val_occupancy_index;
  GruRefinerParams model;
  GruTrainerParams training;
  CostVolumeTraining cost_volume;
  double selection_fraction = 0.1;  // of the training split's scenes, held out to choose the epoch
  int epochs = 25;
  int max_train_samples = 0, max_val_samples = 0;
  template <class A>
  void visit(A& a) {
    inputs.visit(a);
    a("rows", rows);
    a("train_split", train_split);
    a("val_split", val_split);
    a("train_occupancy_index", train_occupancy_index);
    a("val_occupancy_index", val_occupancy_index);
    a("selection_fraction", selection_fraction, Domain::halfOpen(0, 1));
    a("model", model);
    a("training", training);
    a("cost_volume", cost_volume);
    a("epochs", epochs, Domain::closed(1, 100000));
    a("max_train_samples", max_train_samples, Domain::closed(0, 100000000));
    a("max_val_samples", max_val_samples, Domain::closed(0, 100000000));
  }
};

// What one trained model reports.
struct TrainedModel {
  std::string name;
  int epoch = 0, samples = 0;
  int volume_epoch = -1;  // -1: no cost volume trained
  std::array<double, 3> l2_argmin{}, l2_volume{}, l2_gru{};
};

// The rows to train: the config's rows, or its flat pipeline as one unnamed model trained into
// <out> itself. Throws ConfigError when a config gives both.
std::vector<RowConfig> gruModelsOf(const TrainGruConfig& cfg, const std::string& config_file);

// Trains one GRU (and, with cost_volume.train, first its learned cost volume) on `pipeline`'s BEV
// stack into `out`: epochs.jsonl, gru.pt (+ .yaml), planner.yaml and summary.md. Throws
// ConfigError when a split gives no samples.
TrainedModel trainGruModel(const TrainGruConfig& cfg, const std::string& name, const PipelineConfig& pipeline,
                           const nuscenes::Dataset& ds, const std::filesystem::path& dataroot,
                           const std::set<std::string>& held_out, const std::filesystem::path& out);

}  // namespace occloop
