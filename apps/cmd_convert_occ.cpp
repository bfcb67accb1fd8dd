// occloop convert-occ IN OUT --to FORMAT: moves occupancy between the OpenOcc v1, Occ3D and
// OpenOcc v2 containers and class orders; resampling to another grid is explicit.

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <sstream>

#include "apps/cli_checks.hpp"
#include "apps/commands.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/occupancy_io.hpp"
#include "core/log/log.hpp"

namespace occloop::apps {
namespace {
namespace fs = std::filesystem;

struct ConvertArgs {
  std::string in, out, to;
  std::string resample_to;
  std::string transform;  // "x,y,z,yaw_deg" target_from_source
  std::string target_frame;
  std::string scene, sample;
};

VolumeFrame nativeFrame(OccFormat f) { return f == OccFormat::OpenOccV1 ? VolumeFrame::Lidar : VolumeFrame::Ego; }
std::string nativeGrid(OccFormat f) { return f == OccFormat::OpenOccV1 ? "openocc_v1" : std::string(toString(f)); }

int runConvert(const ConvertArgs& args) {
  const OccFormat target = occFormatFromString(args.to);
  OccFormat source_format;
  OccupancyVolume volume = readOccupancyFile(args.in, &source_format);
  std::cout << "read " << args.in << " as " << toString(source_format) << ": " << volume.spec().describe() << ", "
            << toString(volume.frame()) << " frame, " << volume.numOccupied() << " occupied voxels\n";

  if (!args.resample_to.empty()) {
    const VoxelGridSpec spec = VoxelGridSpec::preset(args.resample_to);
    const VolumeFrame frame = args.target_frame.empty() ? nativeFrame(target) : volumeFrameFromString(args.target_frame);
    volume = volume.resampled(spec, frame, (args.transform.empty() ? SE3() : parsePoseText(args.transform, "--transform")));
    std::cout << "resampled to " << spec.describe() << " (" << toString(frame) << " frame), "
              << volume.numOccupied() << " occupied voxels\n";
  } else if (!args.transform.empty()) {
    throw std::invalid_argument("--transform needs --resample-to");
  }

  const ClassScheme scheme = target == OccFormat::Occ3D ? ClassScheme::Occ3D : ClassScheme::OpenOcc;
  std::int64_t unmapped = 0;
  volume = volume.withScheme(scheme, &unmapped);
  if (unmapped > 0) {
    log().warn("{} voxels of Occ3D class 'others' have no OpenOcc class and became free", unmapped);
  }
  if (target != OccFormat::OpenOccV1 && !volume.spec().sameGrid(VoxelGridSpec::preset(nativeGrid(target)))) {
    log().warn("the {} container carries no grid metadata and implies the {} grid; this volume is on {} "
               "(resample with --resample-to {} --transform ...)",
               toString(target), nativeGrid(target), volume.spec().describe(), nativeGrid(target));
  }

  fs::path out = args.out;
  if (target == OccFormat::OpenOccV1) {
    const fs::path in = args.in;
    const std::string sample = !args.sample.empty() ? args.sample
                               : in.has_parent_path() ? in.parent_path().filename().string()
                                                      : std::string("sample");
    const std::string scene = !args.scene.empty()             ? args.scene
                              : in.parent_path().has_parent_path() ? in.parent_path().parent_path().filename().string()
                                                                   : std::string("scene");
    const fs::path scene_dir = childPath(out, scene, "scene (--scene, or the input's grandparent folder)");
    const fs::path sample_stem = childPath(scene_dir, sample, "sample (--sample, or the input's parent folder)");
    fs::create_directories(scene_dir);
    const auto files = writeOpenOccV1(sample_stem, volume);
    OpenOccIndex index;
    index.spec = volume.spec();
    index.frame = volume.frame();
    index.entries.push_back({scene, sample, fs::relative(files.occ, out),
                             volume.hasFlow() ? fs::relative(files.flow, out) : fs::path(),
                             volume.hasCameraMask() ? fs::relative(files.invalid, out) : fs::path()});
    writeOpenOccIndex(out / "occ_index.json", index);
    if (volume.hasLidarMask()) log().warn("OpenOcc v1 has no LiDAR-visibility mask: mask_lidar was dropped");
    std::cout << "wrote " << files.occ.string() << " and " << (out / "occ_index.json").string() << "\n";
  } else {
    if (fs::is_directory(out) || out.extension() != ".npz") out /= "labels.npz";
    if (out.has_parent_path()) fs::create_directories(out.parent_path());
    if (target == OccFormat::Occ3D) {
      writeOcc3d(out, volume);
    } else {
      writeOpenOccV2(out, volume);
    }
    std::cout << "wrote " << out.string() << "\n";
  }
  return 0;
}

}  // namespace

Command addConvertOccCommand(CLI::App& app) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* sub = app.add_subcommand("convert-occ", "Convert occupancy between OpenOcc v1, Occ3D and OpenOcc v2");
  sub->add_option("in", args->in, "Input: an OpenOcc index .json or folder, an _occ.npy, or a labels.npz")
      ->required();
  sub->add_option("out", args->out, "Output: a folder (openocc_v1) or a labels.npz path")->required();
  sub->add_option("--to", args->to, "Target format")
      ->required()
      ->check(CLI::IsMember({"openocc_v1", "occ3d", "openocc_v2"}));
  sub->add_option("--resample-to", args->resample_to, "Resample onto a preset grid (majority vote per voxel)")
      ->check(CLI::IsMember({"openocc_v1", "occ3d", "openocc_v2"}));
  sub->add_option("--transform", args->transform,
                  "Target-from-source transform for resampling: 'x,y,z,yaw_deg' or 'x,y,z,qw,qx,qy,qz'")
      ->check(poseText());
  sub->add_option("--target-frame", args->target_frame, "Frame of the resampled volume (lidar|ego)")
      ->check(CLI::IsMember({"lidar", "ego"}));
  sub->add_option("--scene", args->scene, "Scene name for the OpenOcc v1 layout (default: from the input path)");
  sub->add_option("--sample", args->sample, "Sample token for the OpenOcc v1 layout (default: from the input path)");
  return {sub, [args] { return runConvert(*args); }};
}

}  // namespace occloop::apps
