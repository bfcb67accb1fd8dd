#pragma once
// Training an OccNet-family model on the frames with occupancy of a dataroot's training split,
// validating on its validation split every `train.validate_every` epochs, the library side of
// `occloop train-occ`. The weights kept are the last epoch's (model.pt): the validation split
// chooses nothing but, with train.calibrate_free_score, the free score written into model.pt.yaml
// (so its figures at that score are not held-out ones: another set's are, as eval-occ's). An interrupted run resumes from resume.pt
// (written after every epoch) when started again with the same model config; epochs.jsonl and
// curves.png grow an epoch at a time, steps.jsonl (the loss per
// train.loss_log_steps window) as it goes.

#include <torch/torch.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/formats/nuscenes/dataset.hpp"
#include "perception/occnet/data_parallel.hpp"
#include "perception/occnet/occ_trainer.hpp"

namespace occloop {

// One candidate of train.calibrate_free_score on the validation split (all voxels, openocc; x 1).
struct FreeScoreRow {
  double free_score = 0.0, miou = 0.0, iou_geo = 0.0, foreground_miou = 0.0, relative_density = 0.0;
};
std::vector<FreeScoreRow> freeScoreSweep(const OccValidation& v);

struct OccTrainingRun {
  std::string config_file;  // the model config, named in errors and the report
  std::filesystem::path out;
  bool restart = false;     // start again even where resume.pt exists
  int64_t stop_after_steps = 0;  // stop after this many steps of this run, a resume point written (0: none)
};

// The order of an epoch's samples (indices of `frames`, a frame set's), from a generator seeded by the run's seed
// and the epoch: data.temporal queue, the frames shuffled; streams, the scenes shuffled and dealt
// to data.streams streams, which take turns, each giving its scene's next frame (a finished
// scene's stream takes the next scene; none left: the stream ends).
std::vector<std::size_t> occEpochOrder(const std::vector<OccFrame>& frames, const OccExperimentConfig& cfg, int64_t epoch);

// Trains `cfg` on `ds` (its occupancy indices under `dataroot`) on `device`, one share of each
// batch per process of `group` (null: alone); the first process validates and writes `run.out`,
// the others wait for it at each epoch's end. Throws ConfigError naming run.config_file for a
// split or an occupancy index that is not there.
void trainOccNet(const OccTrainingRun& run, const OccExperimentConfig& cfg, const nuscenes::Dataset& ds,
                 const std::filesystem::path& dataroot, const torch::Device& device, DataParallelGroup* group);

// occloop calibrate-occ: train.calibrate_free_score of `cfg` for an existing checkpoint on `cfg`'s
// validation split of `ds`, the model the checkpoint's own. Writes `out`/model.pt (the weights),
// model.pt.yaml (its config at the chosen free score) and calibration.json / calibration.md
// (every candidate); returns the chosen free score. ConfigError naming `config_file` without
// candidates.
double calibrateOccNetCheckpoint(const std::filesystem::path& checkpoint, const std::string& config_file,
                                 const OccExperimentConfig& cfg, const nuscenes::Dataset& ds,
                                 const std::filesystem::path& dataroot, const torch::Device& device,
                                 const std::filesystem::path& out);

}  // namespace occloop
