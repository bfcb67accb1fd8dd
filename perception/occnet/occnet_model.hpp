#pragma once
// The OccNet family as one module (occnet_config.hpp says which kind): images -> ResNet + FPN ->
// BEV encoder -> cascade voxel decoder (or BEVNet's / VoxelNet's lift) -> heads (occupancy and
// flow on the voxels; BEV segmentation and 3-D detection on the BEV).
//
// Temporal state is the caller's (a perception source keeps it per scene and drops it at a scene
// change; training runs a queue's earlier frames without gradients): forward takes the previous
// frame's OccNetState and returns this frame's, and the previous features are aligned to the
// current frame by the two ego poses. An empty state is a scene's first frame.

#include <torch/torch.h>

#include <vector>

#include "perception/occnet/backbone.hpp"
#include "perception/occnet/bev_encoder.hpp"
#include "perception/occnet/detection_head.hpp"
#include "perception/occnet/heads.hpp"
#include "perception/occnet/occnet_config.hpp"
#include "perception/occnet/part_times.hpp"
#include "perception/occnet/voxel_decoder.hpp"

namespace occloop {

// ImageNet normalization of RGB images in [0, 1] (torchvision's, for its ResNet weights).
inline constexpr std::array<double, 3> kImageMean = {0.485, 0.456, 0.406};
inline constexpr std::array<double, 3> kImageStd = {0.229, 0.224, 0.225};

struct OccNetInput {
  torch::Tensor images;            // (N, cams, 3, H, W), normalized by kImageMean / kImageStd
  torch::Tensor img_from_frame;    // (N, cams, 4, 4): intrinsics x camera_from_frame, pixels
  torch::Tensor world_from_frame;  // (N, 4, 4): the frame's pose, for the temporal alignment
};

struct OccNetState {
  torch::Tensor bev;                  // occnet, bevnet: the BEV (N, C, H, W)
  std::vector<torch::Tensor> voxels;  // occnet: each stage's volume; voxelnet: its volume
  torch::Tensor world_from_frame;     // (N, 4, 4)
  bool empty() const { return !world_from_frame.defined(); }
  OccNetState detached() const;
};

struct OccNetOutput {
  torch::Tensor occupancy;     // (N, classes, Z, H, W) logits on grid.occupancy (free: no channel)
  torch::Tensor flow;          // (N, 2, Z, H, W) when heads.flow, else undefined
  torch::Tensor segmentation;  // (N, segmentation_classes, H, W) logits on grid.segmentation
  DetectionOutput detection;   // when heads.detection.queries > 0
  OccNetState state;
};

class OccNetImpl : public torch::nn::Module {
 public:
  explicit OccNetImpl(const OccNetConfig& config);
  OccNetOutput forward(const OccNetInput& input, const OccNetState& previous = {});
  const OccNetConfig& config() const { return config_; }

  // The camera features the encoders read: FPN levels (N, cams, C, h, w) with the camera and
  // level embeddings added.
  CameraFeatures encodeImages(const OccNetInput& input);
  // Times forward's parts into `times` (the benchmark's profile; null: nothing timed).
  void setPartTimes(PartTimes* times);

  ResNet backbone{nullptr};
  Fpn neck{nullptr};

 private:
  torch::Tensor occupancyDescriptor(const CameraFeatures& cameras, const OccNetState& aligned,
                                    OccNetState& state, torch::Tensor& bev_features);
  OccNetState alignPrevious(const OccNetState& previous, const torch::Tensor& world_from_frame) const;

  OccNetConfig config_;
  PartTimes* times_ = nullptr;
  torch::Tensor camera_embeds_, level_embeds_;
  BevEncoder encoder_{nullptr};
  VoxelDecoder decoder_{nullptr};
  ColumnLift lift_{nullptr};
  torch::nn::Embedding voxel_queries_{nullptr};
  VoxelPositionalEmbedding voxel_positions_{nullptr};
  std::vector<QueryLayer> voxel_layers_;
  torch::nn::Conv2d compact_{nullptr};
  VoxelUpsample upsample_{nullptr};  // heads.upsample; null: none
  VoxelMlp occupancy_head_{nullptr}, flow_head_{nullptr};
  torch::nn::Sequential segmentation_head_{nullptr};
  DetectionHead detection_head_{nullptr};
};
TORCH_MODULE(OccNet);

// The predicted labels (N, Z, H, W), 0..classes (classes = free): the argmax over the occupancy
// logits' sigmoid scores with the constant free score appended.
torch::Tensor occupancyLabels(const torch::Tensor& logits, double free_score);

// Parameter counts of a model's parts, for the benchmark and the notes.
struct OccNetParameterCounts {
  int64_t backbone = 0, neck = 0, queries = 0, encoder = 0, decoder = 0, heads = 0, total = 0;
};
OccNetParameterCounts countParameters(OccNet& model);

}  // namespace occloop
