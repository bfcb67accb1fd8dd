// occloop baseline-occ --train TRAIN_INDEX --gt GT_INDEX --kind ground|majority: the trivial
// occupancy predictors (perception/metrics/occupancy_baselines.hpp) fitted on a training index and
// written as an OpenOcc v1 prediction index for every frame of GT_INDEX, for eval-occ.

#include <fmt/format.h>

#include <iostream>

#include "apps/commands.hpp"
#include "core/formats/file_lock.hpp"
#include "core/formats/occupancy_io.hpp"
#include "core/log/log.hpp"
#include "perception/metrics/occupancy_baselines.hpp"

namespace occloop::apps {
namespace fs = std::filesystem;
namespace {

struct BaselineOccArgs {
  std::string train, gt, kind = "majority";
  std::string out = "results/baseline_occ";
};

int runBaselineOcc(const BaselineOccArgs& args) {
  const fs::path out = args.out;
  const OutputFolderLock lock(out, "baseline-occ");
  const OpenOccIndex train = readOpenOccIndex(args.train);
  if (train.entries.empty()) throw std::runtime_error(args.train + ": no frames");
  OccupancyBaselineFit fit(train.spec, train.frame);
  Progress progress("baseline-occ fit", static_cast<std::int64_t>(train.entries.size()));
  for (const auto& e : train.entries) {
    fit.add(readOpenOccV1Entry(args.train, train, e));
    progress.advance();
  }
  progress.finish();
  const OpenOccIndex gt = readOpenOccIndex(args.gt);
  if (!gt.spec.sameGrid(train.spec) || gt.frame != train.frame) {
    throw std::runtime_error(fmt::format("{} is on {} ({} frame), the training index {} on {} ({} frame)", args.gt,
                                         gt.spec.describe(), toString(gt.frame), args.train, train.spec.describe(),
                                         toString(train.frame)));
  }
  // One volume for every frame: each entry points at the same files.
  const fs::path dir = out / "openocc_v1";
  const auto files = writeOpenOccV1(dir / args.kind, fit.predict(args.kind));
  OpenOccIndex pred;
  pred.spec = gt.spec;
  pred.frame = gt.frame;
  for (const auto& e : gt.entries) pred.entries.push_back({e.scene, e.sample_token, fs::relative(files.occ, dir), {}, {}});
  writeOpenOccIndex(dir / "occ_pred.json", pred);
  std::cout << fmt::format("baseline-occ: '{}' fitted on {} training frames, written for the {} frames of {}: {}\n", args.kind,
                           fit.volumes(), gt.entries.size(), args.gt, (dir / "occ_pred.json").string());
  return 0;
}

}  // namespace

Command addBaselineOccCommand(CLI::App& app) {
  auto args = std::make_shared<BaselineOccArgs>();
  CLI::App* sub = app.add_subcommand("baseline-occ", "A trivial occupancy predictor (all ground, per-voxel majority) for eval-occ");
  sub->add_option("--train", args->train, "The training split's OpenOcc v1 index (the fit)")->required()->check(CLI::ExistingFile);
  sub->add_option("--gt", args->gt, "The OpenOcc v1 index of the frames to predict")->required()->check(CLI::ExistingFile);
  sub->add_option("--kind", args->kind, "ground or majority")->capture_default_str()->check(CLI::IsMember(occupancyBaselineKinds()));
  sub->add_option("--out", args->out, "Results folder (openocc_v1/occ_pred.json)")->capture_default_str();
  return {sub, [args] { return runBaselineOcc(*args); }};
}

}  // namespace occloop::apps
