#pragma once
// The frames train-occ learns from and validates on: key frames of a nuScenes-layout dataroot that
// an OpenOcc v1 index has occupancy for, with their cameras, and the tensors of a batch.
//
// The model's frame is the occupancy's (OpenOcc v1: the key frame's LiDAR frame): the cameras'
// projections, the temporal alignment's poses and the BEV segmentation targets are all in it.
// Targets: labels (Z, H, W) on the model's grid (model.grid: its range and occupancy dims; where
// that is not the index's grid, the labels are resampled onto it, by majority vote or a rule that
// keeps small objects, flow averaged, as a coarse model trains at its own resolution), flow (2, Z, H, W), and BEV segmentation (drivable area and
// lane dividers from the map expansion, vehicle and pedestrian box footprints), each layer 0/1,
// and with a detection head the frame's boxes (detectionTargets).

#include <torch/torch.h>

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/formats/nuscenes/dataset.hpp"
#include "core/formats/nuscenes/map_expansion.hpp"
#include "core/formats/occupancy_io.hpp"
#include "core/image/image.hpp"
#include "perception/occnet/occnet_model.hpp"

namespace occloop {

struct OccFrame {
  std::string scene, sample_token;
  std::vector<std::filesystem::path> images;    // one per channel, in the config's order
  std::vector<Eigen::Matrix4d> img_from_frame;  // pixels of the stored images
  std::vector<std::array<int, 2>> image_hw;     // stored H, W
  Eigen::Matrix4d world_from_frame = Eigen::Matrix4d::Identity();
  std::size_t entry = 0;  // into the index
  int previous = -1;      // the scene's previous key frame in the set, -1 for its first
};

struct OccTargets {
  torch::Tensor labels;        // (N, Z, H, W) int64, 0..classes (classes = free)
  torch::Tensor flow;          // (N, 2, Z, H, W)
  torch::Tensor segmentation;  // (N, 4, H, W) float 0/1 on the model's segmentation grid
  std::vector<DetectionTargets> detection;  // per row, with a detection head (detection_head.hpp)
};

class OccFrameSet {
 public:
  // The key frames of `scenes` (in scene then time order) with an entry in the index at
  // `index_json` and every channel; at most `max_frames` (0: all), whole scenes first. Throws
  // std::runtime_error naming the index, the sample or the channel that is missing. Without an
  // index (an empty path: inference) every key frame of the scenes, in `frame`, and no targets;
  // with one, the index's frame must be `frame` (std::invalid_argument otherwise).
  static OccFrameSet build(const nuscenes::Dataset& dataset, const std::filesystem::path& index_json,
                           const std::vector<std::string>& scenes, const std::vector<std::string>& channels,
                           int64_t max_frames = 0, VolumeFrame frame = VolumeFrame::Lidar);
  OccFrameSet() = default;
  OccFrameSet(OccFrameSet&&) = default;  // maps_ points into map_by_location_'s nodes, which a move keeps
  OccFrameSet& operator=(OccFrameSet&&) = default;
  OccFrameSet(const OccFrameSet&) = delete;
  OccFrameSet& operator=(const OccFrameSet&) = delete;

  const std::vector<OccFrame>& frames() const { return frames_; }
  const OpenOccIndex& index() const { return index_; }
  bool hasLabels() const { return !index_json_.empty(); }
  // The frame of the grids (OpenOcc v1: the LiDAR frame) in the key frame's ego frame.
  const SE3& egoFromFrame(std::size_t frame) const { return ego_from_frame_[frame]; }
  std::size_t size() const { return frames_.size(); }
  // The frames of a training sample ending at `frame`: up to `queue` frames back in its scene,
  // oldest first.
  std::vector<std::size_t> queueOf(std::size_t frame, int64_t queue) const;

  // The model's input for frames (one batch row each), images resized to `image_size` (H, W).
  OccNetInput input(const std::vector<std::size_t>& frames, const std::array<int64_t, 2>& image_size) const;
  // Labels finer than the model's grid are resampled onto it by `rule`.
  OccTargets targets(const std::vector<std::size_t>& frames, const OccNetConfig& model, const ResampleRule& rule = {}) const;
  // One frame's BEV segmentation target (layers, H, W) on the model's segmentation grid.
  torch::Tensor segmentationTarget(std::size_t frame, const OccNetConfig& model) const;
  // A frame's annotated boxes in the model's frame (every category, with velocity where known).
  const std::vector<Box3D>& boxes(std::size_t frame) const { return boxes_[frame]; }
  // The ground-truth volume of one frame, as the index stores it.
  OccupancyVolume volume(std::size_t frame) const;

 private:
  std::filesystem::path index_json_;
  OpenOccIndex index_;
  std::vector<OccFrame> frames_;
  std::vector<SE3> ego_from_frame_;
  std::vector<std::vector<Box3D>> boxes_;           // per frame, in the frame's frame
  std::vector<const nuscenes::MapExpansion*> maps_;  // per frame, null without a map
  std::map<std::string, nuscenes::MapExpansion> map_by_location_;
};

// data.resample and data.min_foreground_fraction as a ResampleRule.
ResampleRule resampleRuleOf(const OccDataConfig& data);

// The model's occupancy grid: grid.range divided into grid.occupancy (Z, H, W) voxels.
VoxelGridSpec modelVoxelGrid(const OccNetConfig& model);

// The model's BEV segmentation grid: grid.range divided into grid.segmentation (H, W) cells, which
// must be square (std::invalid_argument naming the key otherwise).
BevGridSpec modelSegmentationGrid(const OccNetConfig& model);

// An RGB image as the model reads it: (3, H, W) resized (bilinear) to `size` and normalized by
// kImageMean / kImageStd.
torch::Tensor imageTensor(const ImageRGB& image, const std::array<int64_t, 2>& size);

// One camera as the model reads it: its image (imageTensor) and its projection from the model's
// frame (4, 4), the intrinsics scaled by the resize.
struct CameraTensors {
  torch::Tensor image, img_from_frame;
};
CameraTensors cameraTensors(const ImageRGB& image, const Eigen::Matrix4d& img_from_frame, const std::array<int64_t, 2>& size);

// A 4 x 4 matrix as a float32 tensor.
torch::Tensor matrixTensor(const Eigen::Matrix4d& m);

}  // namespace occloop
