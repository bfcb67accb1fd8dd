#pragma once
// OccNet's 3-D detection head (reference.md section 3: "3-D detection, DETR-style"), BEVFormer's
// DETR3D-style head on the BEV at a small scale:
//
// - `queries` learned queries, each with a positional part; a linear map of the positional part,
//   through a sigmoid, is the query's reference point (x, y, z normalized to the grid range);
// - `layers` decoder layers: self-attention among the queries, deformable cross-attention into the
//   BEV at the reference point's (x, y), a feed-forward block, each followed by LayerNorm;
// - per layer a classification branch (10 nuScenes classes, sigmoid) and a regression branch of
//   the box code (cx, cy, log w, log l, cz, log h, sin yaw, cos yaw, vx, vy) whose centre is a
//   refinement of the reference point (inverse sigmoid + offset, BEVFormer's with_box_refine) in
//   metres of the model's frame; the next layer starts from the refined point, detached.
//
// Training matches each layer's predictions to the frame's boxes one to one (the Hungarian
// method, core/math/linear_assignment.hpp) at BEVFormer's cost: focal classification cost x 2
// + L1 of the first eight code entries x 0.25. Losses per layer: sigmoid focal loss (gamma 2,
// alpha 0.25) over every query (unmatched ones all-negative) and L1 of the matched codes, the
// velocity entries weighted 0.2 (BEVFormer's code_weights); summed over layers, divided by the
// number of boxes (an argument: data-parallel training passes the all-reduced count).
// Targets: the frame's boxes of the ten detection classes whose centre lies in the grid's x, y
// range; an unknown velocity counts as 0 (mmdetection3d's rule).

#include <torch/torch.h>

#include <array>
#include <vector>

#include "core/classes/class_tables.hpp"
#include "core/geometry/box.hpp"
#include "perception/occnet/deformable_attention.hpp"

namespace occloop {

inline constexpr int64_t kBoxCodeSize = 10;

struct DetectionHeadOptions {
  int64_t embed_dims = 256;  // the BEV's channels
  int64_t classes = kNumDetectionClasses;
  int64_t queries = 900;
  int64_t layers = 6;
  int64_t heads = 8;
  int64_t points = 4;
  int64_t ffn_dims = 512;
  std::array<double, 6> range{-50.0, -50.0, -5.0, 50.0, 50.0, 3.0};
};

// Every layer's outputs, the last one the head's prediction.
struct DetectionOutput {
  std::vector<torch::Tensor> logits;  // per layer (N, queries, classes)
  std::vector<torch::Tensor> codes;   // per layer (N, queries, kBoxCodeSize)
  bool defined() const { return !logits.empty(); }
};

class DetectionHeadImpl : public torch::nn::Module {
 public:
  explicit DetectionHeadImpl(const DetectionHeadOptions& options);
  // bev (N, C, H, W), x along W and y along H over the range.
  DetectionOutput forward(const torch::Tensor& bev);

 private:
  struct Layer {
    torch::nn::MultiheadAttention self_attention{nullptr};
    DeformableAttention cross_attention{nullptr};
    torch::nn::Sequential ffn{nullptr}, classify{nullptr}, regress{nullptr};
    torch::nn::LayerNorm norm1{nullptr}, norm2{nullptr}, norm3{nullptr};
  };
  DetectionHeadOptions options_;
  torch::nn::Embedding query_embed_{nullptr};
  torch::nn::Linear reference_{nullptr};
  std::vector<Layer> layers_;
};
TORCH_MODULE(DetectionHead);

// One frame's targets: codes (M, kBoxCodeSize) and labels (M) int64 (DetectionClass).
struct DetectionTargets {
  torch::Tensor codes, labels;
  int64_t size() const { return labels.defined() ? labels.size(0) : 0; }
};
DetectionTargets detectionTargets(const std::vector<Box3D>& boxes, const std::array<double, 6>& range);

// The box code of a box (its centre and size in metres, yaw in radians).
std::array<float, kBoxCodeSize> encodeBox(const Box3D& box);
Box3D decodeBox(const float* code);

// The matching of one layer's predictions of a frame, logits (queries, classes) and codes
// (queries, kBoxCodeSize), to its targets: (query, target) pairs, queries ascending.
std::vector<std::pair<int64_t, int64_t>> matchDetections(const torch::Tensor& logits, const torch::Tensor& codes,
                                                         const DetectionTargets& targets);

// The unnormalized loss sums of row `row` over every layer.
struct DetectionLossSums {
  torch::Tensor classification, regression;
};
DetectionLossSums detectionLossSums(const DetectionOutput& out, int64_t row, const DetectionTargets& targets);

// The head's detections of row `row`: the `max_boxes` best (query, class) scores of the last
// layer (BEVFormer's NMS-free coder), best first, boxes in the model's frame.
struct Detection {
  Box3D box;  // velocity (vx, vy, 0)
  DetectionClass name = DetectionClass::Car;
  double score = 0.0;
};
std::vector<Detection> decodeDetections(const DetectionOutput& out, int64_t row, int64_t max_boxes);

}  // namespace occloop
