// occloop eval-occ --gt GT --pred PRED [--convention openocc|occ3d] [--dataroot DIR] --out DIR:
// semantic occupancy metrics of predictions against ground truth, and with the frames' dataroot
// RayIoU and the occupancy -> LiDAR-seg mIoU (perception/metrics/ssc_evaluation.hpp), and with a BEV
// segmentation index its IoU per layer (perception/metrics/bev_segmentation_metrics.hpp); with
// --against PRED2, the differences from another prediction with intervals paired by scene; with
// --boxes, the irregular-object study (perception/metrics/irregular_objects.hpp).

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <optional>

#include "apps/commands.hpp"
#include "apps/dataset_args.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/file_lock.hpp"
#include "core/formats/json_io.hpp"
#include "core/config/yaml_config.hpp"
#include "perception/metrics/bev_segmentation_metrics.hpp"
#include "perception/metrics/detection_io.hpp"
#include "perception/metrics/ssc_evaluation.hpp"

namespace occloop::apps {
namespace {

struct EvalOccArgs {
  std::string gt, pred;
  std::string convention = "openocc";
  std::string dataroot, version = "v1.0-synth";
  std::string segmentation;  // a BEV segmentation index (with dataroot)
  std::string against;       // another prediction, compared with --pred scene by scene
  std::string boxes;         // "gt" or a detection results file (with dataroot): the irregular-object study
  double box_min_score = 0.3;
  std::string out = "results/eval_occ";
};

int runEvalOcc(const EvalOccArgs& args) {
  const std::filesystem::path out = args.out;
  const OutputFolderLock lock(out, "eval-occ");
  std::optional<nuscenes::Dataset> ds;
  if (!args.dataroot.empty()) {
    requireVersionFolder(args.dataroot, args.version, "--version");
    ds.emplace(nuscenes::Dataset::load(args.dataroot, args.version));
  }
  if (!args.segmentation.empty() && !ds) throw ConfigError("--segmentation needs --dataroot (the labels come from its maps and boxes)");
  std::optional<SscBoxes> boxes;
  if (!args.boxes.empty()) {
    if (!ds) throw ConfigError("--boxes needs --dataroot (the boxes are placed with its poses)");
    boxes.emplace();
    boxes->min_score = args.box_min_score;
    if (args.boxes == "gt") {
      boxes->boxes = loadDetectionGroundTruth(*ds, {}).boxes;
      boxes->source = "the annotated boxes of " + args.dataroot;
    } else {
      boxes->boxes = readDetectionResults(args.boxes, DetectionEvalConfig{});
      boxes->source = fmt::format("{} (score >= {})", args.boxes, args.box_min_score);
    }
  }
  const SscEvaluation e = evaluateSsc(args.gt, args.pred, args.convention, ds ? &*ds : nullptr, boxes ? &*boxes : nullptr);
  auto json = toJson(e);
  std::string md = toMarkdown(e);
  if (!args.segmentation.empty()) {
    const BevSegmentationEvaluation seg = evaluateBevSegmentation(*ds, args.segmentation);
    json["bev_segmentation"] = toJson(seg);
    md += toMarkdown(seg);
  }
  if (!args.against.empty()) {
    const SscPairedComparison c = comparePaired(e, evaluateSsc(args.gt, args.against, args.convention));
    json["against"] = toJson(c);
    json["against"]["prediction"] = args.against;
    md += toMarkdown(c, args.against);
  }
  writeJsonFile(out / "occupancy_metrics.json", json, 2);
  writeFileAtomically(out / "occupancy_metrics.md", md);
  std::cout << md << "\nwritten: " << out.string() << "/{occupancy_metrics.md, occupancy_metrics.json}\n";
  return 0;
}

}  // namespace

Command addEvalOccCommand(CLI::App& app) {
  auto args = std::make_shared<EvalOccArgs>();
  const char* forms = "an OpenOcc v1 index .json or a folder of <scene>/<sample_token>/labels.npz";
  CLI::App* sub = app.add_subcommand("eval-occ", "Semantic occupancy metrics (mIoU, IoU_geo) of predictions");
  sub->add_option("--gt", args->gt, std::string("Ground truth: ") + forms)->required();
  sub->add_option("--pred", args->pred, std::string("Predictions: ") + forms)->required();
  sub->add_option("--convention", args->convention,
                  "openocc (OccNet's SSCMetrics) or occ3d (Occ3D's Metric_mIoU); see README")
      ->capture_default_str()
      ->check(CLI::IsMember({"openocc", "occ3d"}));
  sub->add_option("--dataroot", args->dataroot,
                  "The frames' nuScenes-layout dataroot: adds RayIoU (1/2/4 m) and the occupancy -> LiDAR-seg mIoU")
      ->check(CLI::ExistingDirectory);
  sub->add_option("--segmentation", args->segmentation,
                  "A BEV segmentation index (infer's segmentation/index.json), with --dataroot: adds BEV segmentation IoU")
      ->check(CLI::ExistingFile);
  sub->add_option("--against", args->against,
                  std::string("Another prediction (") + forms + "): the differences with intervals paired by scene");
  sub->add_option("--boxes", args->boxes,
                  "gt (the dataroot's annotations) or a detection results file, with --dataroot: boxes voxelized on the "
                  "ground truth's grid against it, the irregular-object study (truck, trailer, construction vehicle)");
  sub->add_option("--box-min-score", args->box_min_score, "Detections scored below are left out (with --boxes FILE)")
      ->capture_default_str();
  sub->add_option("--version", args->version, "Dataset version folder (with --dataroot)")->capture_default_str();
  sub->add_option("--out", args->out, "Results folder")->capture_default_str();
  return {sub, [args] { return runEvalOcc(*args); }};
}

}  // namespace occloop::apps
