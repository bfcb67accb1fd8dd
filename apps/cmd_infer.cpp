// occloop infer --checkpoint model.pt: runs an OccNet-family checkpoint over every key frame of a
// split (the temporal state carried through each scene) and writes its occupancy (OpenOcc v1 and
// the Occ3D layout), BEV segmentation (core/formats/bev_segmentation_io.hpp) and, with a detection
// head, its detections (detections.json, the nuScenes detection results format, global frame), so
// that the open loop's pred_occupancy, pred_segmentation and pred_boxes sources read them and
// eval-occ / eval-det score them.

#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "apps/cli_checks.hpp"
#include "apps/commands.hpp"
#include "apps/dataset_args.hpp"
#include "apps/torch_args.hpp"
#include "core/config/yaml_config.hpp"
#include "core/formats/bev_segmentation_io.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/file_lock.hpp"
#include "core/formats/npy.hpp"
#include "core/formats/occupancy_io.hpp"
#include "core/log/log.hpp"
#include "perception/metrics/detection_io.hpp"
#include "perception/occnet/occ_trainer.hpp"
#include "sim/openloop/log_samples.hpp"
#include "sim/pipeline/run_info.hpp"

namespace occloop::apps {
namespace fs = std::filesystem;

namespace {

struct InferArgs {
  std::string checkpoint;
  DatasetArgs dataset;
  std::string version = "v1.0-synth";
  std::string split = "synth_val";
  std::string out = "results/infer";
  TorchArgs torch;
  int64_t max_frames = 0;
};

// Writes one frame's outputs and records them in the indexes.
class InferenceWriter {
 public:
  InferenceWriter(fs::path out, const OccNetConfig& model) : out_(std::move(out)), model_(model) {
    occ_.spec = VoxelGridSpec::preset("openocc_v1");
    occ_.frame = volumeFrameFromString(model.grid.frame);
    seg_.grid = modelSegmentationGrid(model);
    seg_.frame = model.grid.frame;
    seg_.layers.assign(bevSegmentationLayers().begin(),
                       bevSegmentationLayers().begin() + std::min<int64_t>(4, model.heads.segmentation_classes));
  }

  void add(const OccFrame& f, int frame_in_scene, const SE3& ego_from_frame, const OccNetOutput& out) {
    const OccupancyVolume like(occ_.spec, occ_.frame, ClassScheme::OpenOcc);
    const OccupancyVolume v = predictedVolume(out, 0, model_, like);
    const fs::path scene_dir = childPath(out_ / "openocc_v1", f.scene, "scene name");
    const auto files = writeOpenOccV1(scene_dir / fmt::format("{:03d}", frame_in_scene), v);
    occ_.entries.push_back({f.scene, f.sample_token, fs::relative(files.occ, out_ / "openocc_v1"),
                            v.hasFlow() ? fs::relative(files.flow, out_ / "openocc_v1") : fs::path(), {}});
    const OccupancyVolume occ3d = v.resampled(VoxelGridSpec::preset("occ3d"), VolumeFrame::Ego, ego_from_frame)
                                      .withScheme(ClassScheme::Occ3D);
    const fs::path occ3d_dir = childPath(childPath(out_ / "occ3d", f.scene, "scene name"), f.sample_token, "sample token");
    fs::create_directories(occ3d_dir);
    writeOcc3d(occ3d_dir / "labels.npz", occ3d);
    if (out.segmentation.defined()) writeSegmentation(f, ego_from_frame, out);
    if (out.detection.defined()) {
      const Eigen::Isometry3d global_from_frame(f.world_from_frame);
      detections_[f.sample_token] = predictedDetections(out, 0, model_, f.sample_token, SE3(global_from_frame));
    }
  }

  void finish() {
    writeOpenOccIndex(out_ / "openocc_v1" / "occ_pred.json", occ_);
    if (!seg_.samples.empty()) writeBevSegmentationIndex(out_ / "segmentation" / "index.json", seg_);
    if (!detections_.sampleTokens().empty()) {
      writeDetectionResults(out_ / "detections.json", detections_,
                            {{"use_camera", true}, {"use_lidar", false}, {"use_radar", false}, {"use_map", false},
                             {"use_external", false}});
    }
  }

  bool hasDetections() const { return !detections_.sampleTokens().empty(); }

 private:
  void writeSegmentation(const OccFrame& f, const SE3& ego_from_frame, const OccNetOutput& out) {
    const auto probs = torch::sigmoid(out.segmentation[0]).to(torch::kCPU, torch::kFloat32).contiguous();
    NpzArchive npz;
    for (std::size_t l = 0; l < seg_.layers.size(); ++l) {
      const auto layer = probs[static_cast<int64_t>(l)].contiguous();
      npz[seg_.layers[l]] = NpyArray::from<float>(
          {static_cast<std::size_t>(layer.size(0)), static_cast<std::size_t>(layer.size(1))},
          std::span<const float>(layer.data_ptr<float>(), static_cast<std::size_t>(layer.numel())));
    }
    const fs::path dir = childPath(out_ / "segmentation", f.scene, "scene name");
    fs::create_directories(dir);
    const fs::path file = childPath(dir, f.sample_token + ".npz", "sample token");
    writeNpz(file, npz);
    seg_.samples[f.sample_token] = {f.scene, fs::relative(file, out_ / "segmentation"), ego_from_frame};
  }

  fs::path out_;
  OccNetConfig model_;
  OpenOccIndex occ_;
  BevSegmentationIndex seg_;
  EvalBoxes detections_;
};

int runInfer(const InferArgs& args) {
  const torch::Device device = torchDevice(args.torch);
  OccNet model = loadOccNetCheckpoint(args.checkpoint);
  model->to(device);
  const OccNetConfig& c = model->config();
  const fs::path dataroot = resolveDataroot(args.dataset);
  const fs::path out = args.out;
  const OutputFolderLock lock(out, "infer");
  writeRunInfo(out, "infer");
  requireVersionFolder(dataroot, args.version, "--version");
  const auto ds = nuscenes::Dataset::load(dataroot, args.version);
  const auto scenes = splitSceneNames(ds, dataroot, args.split);
  const OccFrameSet frames =
      OccFrameSet::build(ds, {}, scenes, c.input.channels, args.max_frames, volumeFrameFromString(c.grid.frame));
  InferenceWriter writer(out, c);
  Progress progress("infer", static_cast<int64_t>(frames.size()));
  const Stopwatch watch;
  torch::NoGradGuard no_grad;
  OccNetState state;
  int frame_in_scene = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const OccFrame& f = frames.frames()[i];
    if (f.previous < 0) state = {}, frame_in_scene = 0;
    const auto in = frames.input({i}, c.input.image_size);
    auto result = model->forward({in.images.to(device), in.img_from_frame.to(device), in.world_from_frame.to(device)}, state);
    state = result.state;
    writer.add(f, frame_in_scene++, frames.egoFromFrame(i), result);
    progress.advance();
  }
  progress.finish();
  writer.finish();
  std::cout << fmt::format("infer: {} frames of {} scenes ({}) in {:.1f} s ({:.2f} frames/s); written {}/openocc_v1/occ_pred.json, "
                           "{}/occ3d/, {}/segmentation/index.json{}\n",
                           frames.size(), scenes.size(), args.split, watch.seconds(), frames.size() / std::max(1e-9, watch.seconds()),
                           out.string(), out.string(), out.string(),
                           writer.hasDetections() ? ", " + (out / "detections.json").string() : "");
  return 0;
}

}  // namespace

Command addInferCommand(CLI::App& app) {
  auto args = std::make_shared<InferArgs>();
  args->dataset.synth_config = "configs/synth/perception.yaml";
  CLI::App* sub = app.add_subcommand("infer", "Run an OccNet-family checkpoint over a split; write occupancy and BEV segmentation");
  sub->add_option("--checkpoint", args->checkpoint, "model.pt of train-occ (its model config beside it, model.pt.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  addDatasetOptions(sub, args->dataset);
  sub->add_option("--version", args->version, "Dataset version folder")->capture_default_str();
  sub->add_option("--split", args->split, "A split of <dataroot>/splits.yaml, or all")->capture_default_str();
  sub->add_option("--out", args->out, "Results folder")->capture_default_str();
  addTorchOptions(sub, args->torch);
  sub->add_option("--max-frames", args->max_frames, "At most this many key frames (0: all)")->check(inDomain(Domain::closed(0, 1e7)));
  return {sub, [args] { return runInfer(*args); }};
}

}  // namespace occloop::apps
