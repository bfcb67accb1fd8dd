// occloop annotate-occ DATAROOT [--version V] [--split S] --out DIR: dense occupancy (+flow)
// labels for a nuScenes-layout dataroot by the OpenOcc pipeline (perception/annotation/).

#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "apps/commands.hpp"
#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/nuscenes/dataset.hpp"
#include "core/log/log.hpp"
#include "perception/annotation/annotate_occ.hpp"
#include "sim/openloop/sample_builder.hpp"

namespace occloop::apps {
namespace {
namespace fs = std::filesystem;

struct AnnotateArgs {
  std::string dataroot, version, split = "all", out, config = "configs/annotation/openocc.yaml";
  std::vector<std::string> scenes;
  int threads = -1;
};

// The one v1.0-* folder of a dataroot when --version is not given.
std::string onlyVersionFolder(const fs::path& dataroot) {
  std::vector<std::string> found;
  if (fs::is_directory(dataroot)) {
    for (const auto& e : fs::directory_iterator(dataroot)) {
      const std::string name = e.path().filename().string();
      if (e.is_directory() && name.rfind("v1.0", 0) == 0) found.push_back(name);
    }
  }
  if (found.size() == 1) return found.front();
  const std::string problem = nuscenes::versionFolderProblem(dataroot, "v1.0-trainval");
  if (found.empty()) throw nuscenes::DatasetError(problem.empty() ? dataroot.string() + ": no v1.0-* folder" : problem);
  std::sort(found.begin(), found.end());
  throw std::invalid_argument(fmt::format("{} holds {} versions ({}): choose one with --version", dataroot.string(),
                                          found.size(), fmt::join(found, ", ")));
}

int runAnnotate(const AnnotateArgs& args) {
  AnnotationConfig cfg = loadYamlFile<AnnotationConfig>(args.config);
  if (args.threads >= 0) cfg.threads = args.threads;
  if (!isSafeFileName(args.split)) throw std::invalid_argument("--split '" + args.split + "' must be a plain name");
  const std::string version = args.version.empty() ? onlyVersionFolder(args.dataroot) : args.version;
  const nuscenes::Dataset ds = nuscenes::Dataset::load(args.dataroot, version);
  AnnotationRequest req;
  req.out = args.out;
  req.split_name = args.split;
  req.scenes = args.scenes.empty() ? splitScenes(args.dataroot, args.split) : args.scenes;
  const AnnotationSummary s = annotateDataset(ds, cfg, req);
  for (const auto& w : s.warnings) log().warn("{}", w);
  std::cout << fmt::format(
      "annotate-occ: {} scenes ({} reused), {} key frames, {} LiDAR points, {} occupied voxels in {:.1f} s ({:.2f} key "
      "frames/s); largest scene's points {:.0f} MB\n",
      s.scenes_done + s.scenes_reused, s.scenes_reused, s.key_frames, s.points, s.occupied_voxels, s.seconds,
      s.seconds > 0 ? double(s.key_frames) / s.seconds : 0.0, s.largest_scene_point_mb);
  for (const std::string& layout : cfg.outputs) std::cout << "wrote " << (fs::path(args.out) / layout).string() << "\n";
  return 0;
}

}  // namespace

Command addAnnotateOccCommand(CLI::App& app) {
  auto args = std::make_shared<AnnotateArgs>();
  CLI::App* sub = app.add_subcommand(
      "annotate-occ", "Dense occupancy and flow labels from LiDAR sweeps and boxes (the OpenOcc pipeline), OpenOcc v1 + Occ3D");
  sub->add_option("dataroot", args->dataroot, "A nuScenes-layout dataroot")->required();
  sub->add_option("--version", args->version, "The tables' folder (default: the dataroot's only v1.0-* folder)");
  sub->add_option("--split", args->split, "A split of <dataroot>/splits.yaml, or all (names occ_gt_<split>.json)");
  sub->add_option("--scene", args->scenes, "Only these scenes (repeatable; overrides --split's scene list)");
  sub->add_option("--config", args->config, "The pipeline's settings and steps")->check(CLI::ExistingFile);
  sub->add_option("--out", args->out, "Output folder (resumes an interrupted run)")->required();
  sub->add_option("--threads", args->threads, "Scenes in parallel (default: the config's)");
  return {sub, [args] { return runAnnotate(*args); }};
}

}  // namespace occloop::apps
