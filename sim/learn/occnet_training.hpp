#pragma once
// Training an OccNet-family model on the frames with occupancy of a dataroot's training split,
// validating on its validation split every `train.validate_every` epochs, the library side of
// `occloop train-occ`. The weights kept are the last epoch's (model.pt): the validation split
// chooses nothing, so its numbers are held-out figures. An interrupted run resumes from resume.pt
// (written after every epoch) when started again with the same model config; epochs.jsonl and
// curves.png grow an epoch at a time.

#include <torch/torch.h>

#include <filesystem>
#include <string>

#include "core/formats/nuscenes/dataset.hpp"
#include "perception/occnet/data_parallel.hpp"
#include "perception/occnet/occ_trainer.hpp"

namespace occloop {

struct OccTrainingRun {
  std::string config_file;  // the model config, named in errors and the report
  std::filesystem::path out;
  bool restart = false;     // start again even where resume.pt exists
};

// Trains `cfg` on `ds` (its occupancy indices under `dataroot`) on `device`, one share of each
// batch per process of `group` (null: alone); the first process validates and writes `run.out`,
// the others wait for it at each epoch's end. Throws ConfigError naming run.config_file for a
// split or an occupancy index that is not there.
void trainOccNet(const OccTrainingRun& run, const OccExperimentConfig& cfg, const nuscenes::Dataset& ds,
                 const std::filesystem::path& dataroot, const torch::Device& device, DataParallelGroup* group);

}  // namespace occloop
