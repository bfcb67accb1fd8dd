// occloop calibrate-occ --config C --checkpoint model.pt: chooses an OccNet-family checkpoint's
// free score (heads.free_score, the occupied-vs-free threshold) on the validation split of C's
// data by C's train.calibrate_free_score, as train-occ does after its last epoch, for checkpoints
// trained without it (sim/learn/occnet_training.hpp, calibrateOccNetCheckpoint). Writes a
// calibrated copy of the checkpoint; infer and the `occnet` source read it like any other.

#include <memory>

#include "apps/commands.hpp"
#include "apps/dataset_args.hpp"
#include "apps/torch_args.hpp"
#include "core/formats/file_lock.hpp"
#include "sim/learn/occnet_training.hpp"
#include "sim/pipeline/run_info.hpp"

namespace occloop::apps {
namespace {

struct CalibrateOccArgs {
  std::string config;
  std::string checkpoint;
  DatasetArgs dataset;
  std::string out = "results/calibrate_occ";
  TorchArgs torch;
};

int runCalibrateOcc(const CalibrateOccArgs& args) {
  const auto cfg = loadOccExperimentConfig(args.config);
  DatasetArgs dataset = args.dataset;
  if (dataset.synth_config.empty()) dataset.synth_config = cfg.data.synth_config;
  const std::filesystem::path dataroot = resolveDataroot(dataset);
  const OutputFolderLock lock(args.out, "calibrate-occ");
  writeRunInfo(args.out, "calibrate-occ");
  requireVersionFolder(dataroot, cfg.data.version, args.config);
  const auto ds = nuscenes::Dataset::load(dataroot, cfg.data.version);
  calibrateOccNetCheckpoint(args.checkpoint, args.config, cfg, ds, dataroot, torchDevice(args.torch), args.out);
  return 0;
}

}  // namespace

Command addCalibrateOccCommand(CLI::App& app) {
  auto args = std::make_shared<CalibrateOccArgs>();
  args->dataset.synth_config.clear();  // the config's data.synth_config unless given
  CLI::App* sub = app.add_subcommand(
      "calibrate-occ", "Choose a checkpoint's free score (its occupied-vs-free threshold) on a validation split");
  sub->add_option("--config", args->config,
                  "The config whose data (validation split) and train.calibrate_free_score (candidates, objective) to use")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--checkpoint", args->checkpoint, "model.pt (its model.pt.yaml beside it)")->required();
  addDatasetOptions(sub, args->dataset);
  sub->add_option("--out", args->out, "Results folder: the calibrated model.pt + model.pt.yaml, calibration.{json,md}")
      ->capture_default_str();
  addTorchOptions(sub, args->torch);
  return {sub, [args] { return runCalibrateOcc(*args); }};
}

}  // namespace occloop::apps
