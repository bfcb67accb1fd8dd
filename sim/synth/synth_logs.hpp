#pragma once
// Synthetic logs in the nuScenes format (`occloop synth`): per scene a seeded town and traffic
// (SUMO), an ego vehicle driven by SUMO on a route (the expert), 2 Hz key frames with a simulated
// LIDAR_TOP sweep (optionally 20 Hz sweeps), every table of nuScenes v1.0 with all fields
// (annotations with instance chains, num_lidar_pts counted from the written sweep, visibility,
// attributes), lidarseg files, CAN-bus pose JSON, a map expansion and a semantic-prior map per
// town, and the exact occupancy of every key frame in OpenOcc v1 format with flow and camera
// visibility. Scenes are written one by one into a parts folder and assembled at the end, so an
// interrupted run keeps its finished scenes and resumes.

#include <filesystem>
#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "sim/traffic/scenario_generation.hpp"
#include "sim/traffic/traffic_sim.hpp"
#include "sim/world/world.hpp"

namespace occloop {

struct SynthConfig {
  std::string version = "v1.0-synth";
  int scenes = 4;
  double scene_seconds = 20.0;
  double warmup_seconds = 40.0;
  double keyframe_interval = 0.5;
  bool sweeps = false;  // 20 Hz LiDAR sweeps between key frames
  bool cameras = false;  // render the six cameras at key frames (JPEG)
  // Which scenes get the camera outputs (images, depth, semantic, visibility masks): all | train |
  // val (e.g. a planning set whose validation split a camera model is scored on).
  std::string camera_scenes = "all";
  double camera_scale = 0.5;  // image size relative to 1600 x 900 (intrinsics scaled to match)
  bool camera_depth = false;     // also depth/<CAM>/<image>.npy (float32 z-depth in m, 0 = sky)
  bool camera_semantic = false;  // also semantic/<CAM>/<image>.png (OpenOcc label, 255 = sky)
  double val_fraction = 0.25;
  std::string annotation_policy = "body";
  double annotation_range_m = 60.0;
  std::string sensor_rig = "configs/sensors/nuscenes_rig.yaml";
  int visibility_pixel_stride = 8;
  bool camera_visibility = true;  // write the camera-visibility mask (_occ_invalid.npy) with the occupancy
  // The grids of the exact occupancy (LiDAR frame, OpenOcc v1 files under occupancy/<grid>/):
  // openocc_v1 always, openocc_v1_0.25 as well for the OccNet paper's voxel-size study.
  std::vector<std::string> occupancy_grids = {"openocc_v1"};
  std::uint64_t seed = 1;
  NetGenerationParams net;
  TripGenerationParams trips;
  WorldParams world;
  TrafficSimParams traffic;
  template <class A>
  void visit(A& a) {
    a("version", version);
    a("scenes", scenes, Domain::closed(1, 10000));
    a("scene_seconds", scene_seconds, Domain::openClosed(0, 3600));
    a("warmup_seconds", warmup_seconds, Domain::closed(0, 3600));
    a("keyframe_interval", keyframe_interval, Domain::closed(0.05, 60));
    a("sweeps", sweeps);
    a("cameras", cameras);
    a.oneOf("camera_scenes", camera_scenes, {"all", "train", "val"});
    a("camera_scale", camera_scale, Domain::openClosed(0, 2));
    a("camera_depth", camera_depth);
    a("camera_semantic", camera_semantic);
    a("val_fraction", val_fraction, Domain::fraction());
    a.oneOf("annotation_policy", annotation_policy, {"body", "full_extent"});
    a("annotation_range_m", annotation_range_m, Domain::openClosed(0, 1000));
    a("sensor_rig", sensor_rig);
    a("visibility_pixel_stride", visibility_pixel_stride, Domain::closed(1, 1000));
    a("camera_visibility", camera_visibility);
    a("occupancy_grids", occupancy_grids);
    a("seed", seed);
    a("net", net);
    a("trips", trips);
    a("world", world);
    a("traffic", traffic);
  }
};

// What the same config generates changes with this version (2: the overlap voxelizer marks every
// voxel a part overlaps; 3: the map expansion has a road block per edge, the lanes of one direction). A set's synth.resolved.yaml holds it above the resolved config
// (synthResolvedText), and the cache keys sets by that text, so a new version makes a new set.
inline constexpr int kSynthGeneratorVersion = 3;
std::string synthResolvedText(const SynthConfig& cfg);

// Whether scene `index` (0-based) is in the validation split: the last round(scenes x val_fraction)
// scenes (at least one).
bool isValScene(const SynthConfig& cfg, int index);
// Whether scene `index` gets camera images (cameras, at camera_scenes) / visibility masks
// (camera_visibility, at camera_scenes).
bool sceneHasCameras(const SynthConfig& cfg, int index);
bool sceneHasVisibilityMasks(const SynthConfig& cfg, int index);

struct SynthSummary {
  int scenes_written = 0, scenes_reused = 0;
  std::int64_t key_frames = 0, annotations = 0, lidar_points = 0;
  // Key frames with an irregular actor / a static obstacle (cone, barrier) within 30 m of the ego.
  std::int64_t irregular_frames = 0, obstacle_frames = 0;
  double seconds = 0;
  std::vector<std::string> train_scenes, val_scenes;
};

// What is wrong with the config's `version` (it names the tables' folder inside the output
// folder, so it must be a plain folder name), or "" when nothing is.
std::string synthVersionProblem(const SynthConfig& config);
// What is wrong with its `occupancy_grids` (openocc_v1 and openocc_v1_0.25 known, openocc_v1
// required), or "".
std::string synthGridsProblem(const SynthConfig& config);

// Generates (or resumes) the set into `out`. `config_dir` resolves relative paths in the config.
SynthSummary generateSynthLogs(const SynthConfig& config, const std::filesystem::path& out,
                               const std::filesystem::path& config_dir = ".");

}  // namespace occloop
