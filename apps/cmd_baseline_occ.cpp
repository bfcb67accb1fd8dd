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
  std::vector<int> oracle_dims = {50, 50, 8};
  std::string resample = "majority";
  double min_foreground_fraction = 0.125;
};

// coarse_oracle: every frame of GT through the coarse grid and back, one file per frame.
int runCoarseOracle(const BaselineOccArgs& args) {
  const fs::path out = args.out, dir = out / "openocc_v1";
  const OutputFolderLock lock(out, "baseline-occ");
  const OpenOccIndex gt = readOpenOccIndex(args.gt);
  const Eigen::Vector3i dims(args.oracle_dims[0], args.oracle_dims[1], args.oracle_dims[2]);
  const ResampleRule rule = resampleRuleNamed(args.resample, args.min_foreground_fraction);
  OpenOccIndex pred;
  pred.spec = gt.spec;
  pred.frame = gt.frame;
  Progress progress("baseline-occ coarse_oracle", static_cast<std::int64_t>(gt.entries.size()));
  for (std::size_t i = 0; i < gt.entries.size(); ++i) {
    const auto& e = gt.entries[i];
    const auto files = writeOpenOccV1(dir / e.scene / fmt::format("{:04d}", i),
                                      coarseOracle(readOpenOccV1Entry(args.gt, gt, e), dims, rule));
    pred.entries.push_back({e.scene, e.sample_token, fs::relative(files.occ, dir), {}, {}});
    progress.advance();
  }
  progress.finish();
  writeOpenOccIndex(dir / "occ_pred.json", pred);
  std::cout << fmt::format("baseline-occ: the {} frames of {} through a {} x {} x {} grid ({}): {}\n", gt.entries.size(),
                           args.gt, dims.x(), dims.y(), dims.z(), args.resample, (dir / "occ_pred.json").string());
  return 0;
}

int runBaselineOcc(const BaselineOccArgs& args) {
  if (args.kind == "coarse_oracle") return runCoarseOracle(args);
  if (args.train.empty()) throw std::invalid_argument("--kind " + args.kind + " needs --train (the fit)");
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
  sub->add_option("--train", args->train, "The training split's OpenOcc v1 index (the fit; not for coarse_oracle)")
      ->check(CLI::ExistingFile);
  sub->add_option("--gt", args->gt, "The OpenOcc v1 index of the frames to predict")->required()->check(CLI::ExistingFile);
  std::vector<std::string> kinds = occupancyBaselineKinds();
  kinds.push_back("coarse_oracle");
  sub->add_option("--kind", args->kind, "ground, majority, or coarse_oracle (the ground truth through a coarser grid: a "
                                        "model's ceiling on it)")
      ->capture_default_str()
      ->check(CLI::IsMember(kinds));
  sub->add_option("--oracle-dims", args->oracle_dims, "coarse_oracle: the coarse grid's voxels x y z (tiny models: 50 50 8)")
      ->expected(3)
      ->capture_default_str();
  sub->add_option("--resample", args->resample, "coarse_oracle: the rule onto the coarse grid")
      ->capture_default_str()
      ->check(CLI::IsMember({"majority", "foreground_priority"}));
  sub->add_option("--min-foreground-fraction", args->min_foreground_fraction,
                  "coarse_oracle with foreground_priority: the share of foreground samples that makes a voxel foreground")
      ->capture_default_str();
  sub->add_option("--out", args->out, "Results folder (openocc_v1/occ_pred.json)")->capture_default_str();
  return {sub, [args] { return runBaselineOcc(*args); }};
}

}  // namespace occloop::apps
