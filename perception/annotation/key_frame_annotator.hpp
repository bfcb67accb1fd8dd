#pragma once
// The labels of one key frame from a scene's accumulated points (the OpenOcc pipeline, reference.md
// section 3): the background of all sweeps in the scene frame, each object's points of all sweeps
// in its box frame placed back with the key frame's box, the majority vote per voxel, label
// propagation, hole filling, flow from the box velocities, and the LiDAR and camera masks.

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/geometry/box.hpp"
#include "core/geometry/camera.hpp"
#include "core/grid/occupancy_volume.hpp"
#include "perception/annotation/annotation_config.hpp"
#include "perception/annotation/scene_sweeps.hpp"
#include "perception/annotation/voxel_votes.hpp"

namespace occloop {

// The grid a key frame's labels are made on and where it sits.
struct AnnotationTarget {
  VoxelGridSpec spec;
  VolumeFrame frame = VolumeFrame::Lidar;
  SE3 global_from_volume;
};

struct KeyFrameInput {
  std::size_t sweep = 0;     // its key-frame sweep in SceneSweeps::sweeps
  std::vector<Box3D> boxes;  // its annotations, global frame (instance set)
  struct Camera {
    PinholeCamera camera;
    SE3 global_from_ego;  // the ego pose at the camera's timestamp
  };
  std::vector<Camera> cameras;
};

struct KeyFrameStats {
  std::int64_t background_points = 0, object_points = 0;  // points that fell into the grid
  std::int64_t unlabelled_voxels = 0, propagated_voxels = 0;
};

class KeyFrameAnnotator {
 public:
  // Keeps references to `scene` and `config`; builds the scene's background tiles and object clouds.
  KeyFrameAnnotator(const SceneSweeps& scene, const AnnotationConfig& config);

  // OpenOcc classes (free 16) on `target`, with flow, camera and LiDAR masks as the config's steps say.
  OccupancyVolume annotate(const KeyFrameInput& frame, const AnnotationTarget& target, KeyFrameStats* stats = nullptr) const;

 private:
  struct Tile {
    std::size_t begin = 0, end = 0;
  };
  void buildBackground();
  void buildObjects();
  void voteBackground(VoxelVotes& votes, const KeyFrameInput& frame, const SE3& volume_from_scene, KeyFrameStats& st) const;
  void voteObjects(VoxelVotes& votes, const KeyFrameInput& frame, const SE3& volume_from_global, KeyFrameStats& st) const;
  void addFlow(OccupancyVolume& volume, const VoxelVotes& votes, const KeyFrameInput& frame, const SE3& volume_from_global) const;
  void markLidar(OccupancyVolume& volume, const KeyFrameInput& frame, const SE3& volume_from_scene) const;

  const SceneSweeps& scene_;
  const AnnotationConfig& cfg_;
  // Accumulated background, scene frame, sorted by tile.
  Eigen::Matrix3Xf background_;
  std::vector<std::uint8_t> background_label_;
  std::unordered_map<std::int64_t, Tile> tiles_;
  // Per object: its points of every sweep, box frame.
  std::vector<Eigen::Matrix3Xf> object_points_;
  std::unordered_map<std::string, std::int32_t> object_of_instance_;
};

}  // namespace occloop
