// occloop eval-det --dataroot DIR --results detections.json [--split S]: nuScenes detection mAP,
// TP errors and NDS of a results file against a split's annotations, the devkit's
// detection_cvpr_2019 protocol (perception/metrics/detection_eval.hpp).

#include <filesystem>
#include <iostream>

#include "apps/commands.hpp"
#include "apps/dataset_args.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/file_lock.hpp"
#include "core/formats/json_io.hpp"
#include "perception/metrics/detection_io.hpp"
#include "sim/openloop/log_samples.hpp"

namespace occloop::apps {
namespace {

struct EvalDetArgs {
  std::string dataroot, results;
  std::string version = "v1.0-synth";
  std::string split = "synth_val";
  std::string out = "results/eval_det";
};

int runEvalDet(const EvalDetArgs& args) {
  const std::filesystem::path out = args.out;
  const OutputFolderLock lock(out, "eval-det");
  requireVersionFolder(args.dataroot, args.version, "--version");
  const auto ds = nuscenes::Dataset::load(args.dataroot, args.version);
  const auto scenes = splitSceneNames(ds, args.dataroot, args.split);
  const DetectionMetrics m = evaluateDetectionResults(ds, scenes, args.results);
  auto json = detectionMetricsJson(m);
  json["results"] = args.results;
  json["split"] = args.split;
  writeJsonFile(out / "detection_metrics.json", json, 2);
  const std::string md = "# Detection (" + args.split + ", " + args.results + ")\n\n" + detectionMetricsMarkdown(m);
  writeFileAtomically(out / "detection_metrics.md", md);
  std::cout << md << "\nwritten: " << out.string() << "/{detection_metrics.md, detection_metrics.json}\n";
  return 0;
}

}  // namespace

Command addEvalDetCommand(CLI::App& app) {
  auto args = std::make_shared<EvalDetArgs>();
  CLI::App* sub = app.add_subcommand("eval-det", "nuScenes detection metrics (mAP, TP errors, NDS) of a results file");
  sub->add_option("--dataroot", args->dataroot, "The nuScenes-layout dataroot holding the split's annotations")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--results", args->results, "A nuScenes detection results JSON (infer writes detections.json)")->required();
  sub->add_option("--version", args->version, "Dataset version folder")->capture_default_str();
  sub->add_option("--split", args->split, "A split of <dataroot>/splits.yaml, or all")->capture_default_str();
  sub->add_option("--out", args->out, "Results folder")->capture_default_str();
  return {sub, [args] { return runEvalDet(*args); }};
}

}  // namespace occloop::apps
