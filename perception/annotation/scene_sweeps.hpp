#pragma once
// The LiDAR sweeps of one scene, ready for accumulation: every LIDAR_TOP sweep (key frames and
// the sweeps between them) in a common scene frame, each point with its lidarseg label (key frames)
// and, after the foreground/background split, the annotated object it lies in and its coordinates
// in that object's box frame (boxes between key frames interpolated, perception/annotation/box_track.hpp).

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "core/formats/nuscenes/dataset.hpp"
#include "core/geometry/transform.hpp"
#include "perception/annotation/annotation_config.hpp"
#include "perception/annotation/box_track.hpp"

namespace occloop {

// Point labels besides the OpenOcc classes 0-15.
inline constexpr std::uint8_t kUnlabelled = 255;  // a sweep without lidarseg: the label is to be found
inline constexpr std::uint8_t kIgnoredLabel = 254;  // lidarseg's ignored categories (noise, ego, ...): dropped

struct SweepPoints {
  std::string token;  // the sample_data token
  std::int64_t timestamp_us = 0;
  bool key_frame = false;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // the LiDAR's position, scene frame
  Eigen::Matrix3Xf xyz;                 // scene frame
  std::vector<std::uint8_t> label;      // OpenOcc label from lidarseg, kUnlabelled or kIgnoredLabel
  std::vector<std::int32_t> object;     // index into SceneSweeps::objects; -1 = background
  Eigen::Matrix3Xf local;               // box-frame coordinates of the points with object >= 0, in their order
};

struct SceneObject {
  std::string instance;
  std::uint8_t label = kIgnoredLabel;  // OpenOcc class of its category; kIgnoredLabel where none fits
  BoxTrack track;                      // global frame
};

struct SceneSweeps {
  std::string scene;
  // The scene frame: the global frame shifted to the first key frame's LiDAR (float points keep
  // millimetres there, while global coordinates run to kilometres).
  SE3 global_from_scene;
  std::vector<SweepPoints> sweeps;  // time order
  std::vector<SceneObject> objects;
  std::int64_t ego_points_removed = 0;
  std::vector<std::string> warnings;  // each names the scene and the token it is about
  std::int64_t points() const;
};

// Loads and splits the sweeps of `scene` (the split only where config.steps.split). Throws
// DatasetError naming the scene and the token for a scene without LiDAR sweeps or a lidarseg
// file of the wrong length.
SceneSweeps loadSceneSweeps(const nuscenes::Dataset& dataset, const nuscenes::Scene& scene,
                            const AnnotationConfig& config);

// The ego's box in the ego frame (rear axle at the origin; the vehicle file's size), enlarged by
// `margin_m` on every side.
Box3D egoBoxInEgoFrame(double margin_m);

// The OpenOcc label of a lidarseg category index (kIgnoredLabel for the ignored ones).
std::uint8_t openOccLabelOfLidarseg(std::uint8_t category_index);

}  // namespace occloop
