#pragma once
// `occloop annotate-occ`: dense occupancy (+flow) labels for a nuScenes-layout dataroot by the
// OpenOcc pipeline (perception/annotation/key_frame_annotator.hpp), scene by scene.
//
// Layout under the output folder:
//   annotate.resolved.yaml                    the config (a folder holds one config's labels)
//   openocc_v1/<scene>/NNN_occ.npy, _flow.npy, _occ_invalid.npy and openocc_v1/occ_gt_<split>.json
//   occ3d/gts/<scene>/<sample token>/labels.npz (semantics, mask_lidar, mask_camera)
//   scenes/<scene>.json                       a finished scene's counts and index entries
// A scene is written under .parts/ and moved into place when complete, then its scenes/ file is
// written: an interrupted run resumes with the scenes that have none, and the index lists only
// finished scenes.

#include <filesystem>
#include <string>
#include <vector>

#include "core/formats/nuscenes/dataset.hpp"
#include "perception/annotation/annotation_config.hpp"

namespace occloop {

struct AnnotationRequest {
  std::filesystem::path out;
  std::vector<std::string> scenes;  // scene names; empty = every scene of the dataset
  std::string split_name = "all";   // names the index file occ_gt_<split>.json
};

struct AnnotationSummary {
  int scenes_done = 0, scenes_reused = 0;
  std::int64_t key_frames = 0, points = 0, occupied_voxels = 0;
  double seconds = 0;
  double largest_scene_point_mb = 0;  // the largest scene's point data (coordinates, labels, objects)
  std::vector<std::string> warnings;
};

// Throws ConfigError for a config problem, DatasetError naming the scene and token for bad data,
// std::runtime_error for an output folder made with another config.
AnnotationSummary annotateDataset(const nuscenes::Dataset& dataset, const AnnotationConfig& config,
                                  const AnnotationRequest& request);

}  // namespace occloop
