#pragma once
// Training and validation of an OccNet-family model (train-occ): the public code's recipe
// (occnet_config.hpp, OccTrainConfig) on the frames of an OccFrameSet.
//
// A training sample is a frame with up to `data.queue - 1` earlier frames of its scene: those run
// without gradients and only build the temporal state (BEVFormer's obtain_history_bev), the last
// one is supervised. Losses, each a sum over the batch divided by the batch's count:
//   occupancy     sigmoid focal loss over every voxel (free as all-negative; the camera mask is
//                 the metrics', not the loss's, as the public OpenOcc code), / occupied voxels
//   flow          L1 on foreground voxels (OpenOcc classes 0-9), / foreground voxels
//   segmentation  binary cross-entropy per BEV cell and layer, / cells x layers
//   detection     the detection head's focal classification and L1 box sums over its layers
//                 (detection_head.hpp), / boxes
// weighted by train.losses. The divisors are counts over the whole batch, so a batch split over
// data-parallel processes gives the gradient of the whole batch once the counts are all-reduced.

#include <torch/torch.h>

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "perception/metrics/bev_segmentation_metrics.hpp"
#include "perception/metrics/detection_eval.hpp"
#include "perception/metrics/occupancy_metrics.hpp"
#include "perception/occnet/occ_training_data.hpp"
#include "perception/occnet/occnet_config.hpp"
#include "perception/occnet/occnet_model.hpp"
#include "perception/occnet/part_times.hpp"

namespace occloop {

struct OccLosses {
  double occupancy = 0.0, flow = 0.0, segmentation = 0.0, detection = 0.0, total = 0.0;
  OccLosses& operator+=(const OccLosses& o) {
    occupancy += o.occupancy, flow += o.flow, segmentation += o.segmentation, detection += o.detection, total += o.total;
    return *this;
  }
  OccLosses dividedBy(double n) const { return {occupancy / n, flow / n, segmentation / n, detection / n, total / n}; }
};

// The unnormalized losses of one output row against row `row` of the targets: the focal-loss sum,
// the flow L1 sum on foreground voxels (undefined without a flow head) and the BCE sum of the BEV
// segmentation (undefined without its head), the detection head's sums (undefined without it).
struct OccLossSums {
  torch::Tensor occupancy, flow, segmentation, detection_classes, detection_boxes;
};
// The losses' optional balance: the focal loss's weights by label (K + 1, free last; see
// occupancyLabelWeights) and the segmentation BCE's positive weight per layer. Undefined: none.
struct OccLossBalance {
  torch::Tensor label_weights, segmentation_pos_weight;
};
OccLossSums occLossSums(const OccNetOutput& out, const OccTargets& targets, int64_t row, const OccNetConfig& model,
                        const OccLossBalance& balance = {});

// train.losses.occupancy_class_balance "inverse_sqrt_frequency" from the label counts of the
// training frames (K + 1, free last): an occupied label's weight is sqrt(n_most / n_label), n_most
// the count of the most frequent occupied label, clamped to [1, max_weight] (a label never seen:
// max_weight); free 1. The classes are balanced among themselves, not against free, so the
// geometry (occupied or free) keeps the reference's weighting.
torch::Tensor occupancyLabelWeights(const std::vector<int64_t>& label_counts, double max_weight);

// The learning-rate factor (of train.learning_rate) at `iteration` of `total_iterations`: mmcv's
// cosine annealing to min_lr_ratio, multiplied during the warm-up by mmcv's linear warm-up
// 1 - (1 - i / warmup) (1 - warmup_ratio).
double occLearningRateFactor(const OccTrainConfig& train, int64_t iteration, int64_t total_iterations);

class DataParallelGroup;

// The tensors of one training step on this process: per sample the inputs of its history frames
// (oldest first; they only build the temporal state) and of its supervised frame, and the
// supervised frames' targets, one row each.
struct OccBatch {
  std::vector<std::vector<OccNetInput>> history;
  std::vector<OccNetInput> inputs;
  OccTargets targets;
  std::size_t size() const { return inputs.size(); }
  std::vector<std::size_t> frames;  // the supervised frames (data.temporal streams: whose state to keep)
  std::vector<int> previous;        // each one's previous frame in its scene, -1 for none
  std::vector<bool> has_next;       // whether its scene goes on (streams: only then is its state kept)
};

// Where a run stands: epochs done, and within the next one the steps done and their loss sums.
struct OccResumePoint {
  int64_t epochs_done = 0;
  int64_t steps_into_epoch = 0;
  OccLosses sums;
};

class OccTrainer {
 public:
  // With `group` (data-parallel training: it outlives the trainer), this process takes the
  // frames of each batch at positions rank, rank + world, ... and the reported losses are the
  // whole batch's.
  OccTrainer(const OccExperimentConfig& config, const torch::Device& device, DataParallelGroup* group = nullptr);

  // This process's share of the samples ending at `frames`, read from the set (images decoded,
  // targets built; `times` gets "data: images" and "data: targets"). Safe to call from another
  // thread while a step runs: train-occ reads the next batch during the current step.
  OccBatch prepare(const OccFrameSet& set, const std::vector<std::size_t>& frames, PartTimes* times = nullptr) const;
  // One optimisation step on a prepared batch; `total_iterations` sizes the schedule.
  OccLosses step(const OccBatch& batch, int64_t total_iterations);
  OccLosses step(const OccFrameSet& set, const std::vector<std::size_t>& frames, int64_t total_iterations) {
    return step(prepare(set, frames), total_iterations);
  }
  // The losses of a batch without updating.
  OccLosses evaluateLosses(const OccBatch& batch);

  // The focal loss's label weights (occupancyLabelWeights; undefined: none).
  void setOccupancyLabelWeights(const torch::Tensor& weights) { balance_.label_weights = weights; }
  // data.temporal streams: samples whose previous frame has a kept state missed it (a stream's
  // first turn after a resume, or a frame trained by another process), since the last call.
  int64_t takeStreamMisses();

  // Times the steps' parts into `times` (the model's forward parts, the history frames, losses,
  // backward, optimizer); null: nothing timed.
  void setPartTimes(PartTimes* times);

  OccNet& model() { return model_; }
  int64_t iteration() const { return iteration_; }
  double learningRate() const { return learning_rate_; }

  // Everything a resumed run needs (weights, optimizer state, iteration, where it stands).
  void saveResume(const std::filesystem::path& file, const OccResumePoint& point) const;
  // Where the saved run stood (a file from before mid-epoch points: at its epochs' end); throws
  // std::runtime_error naming the file when it cannot be read or was written for another model
  // config.
  OccResumePoint loadResume(const std::filesystem::path& file);

 private:
  OccLosses run(const OccBatch& batch, bool backward);
  // The temporal state the history frames build (no gradients, in evaluation mode as BEVFormer),
  // or with data.temporal streams the kept state of the sample's previous frame.
  OccNetState historyState(const OccBatch& batch, std::size_t sample);
  // The whole batch's losses from this process's (summed over the group).
  OccLosses reduced(const OccLosses& local);

  OccExperimentConfig config_;
  torch::Device device_;
  OccNet model_{nullptr};
  std::unique_ptr<torch::optim::AdamW> optimizer_;
  DataParallelGroup* group_ = nullptr;
  PartTimes* times_ = nullptr;
  OccLossBalance balance_;
  std::map<std::size_t, OccNetState> stream_states_;  // by the frame whose forward left it
  int64_t stream_misses_ = 0;
  int64_t iteration_ = 0;
  double learning_rate_ = 0.0;
};

// Validation: every frame of the set in scene order, the temporal state carried from frame to
// frame within a scene (as at inference), confusion matrices with and without the camera mask,
// and the masked one per scene (for intervals over scenes).
// BEV segmentation: BevSegmentationConfusion (bev_segmentation_metrics.hpp) fed with tensors.
struct BevSegmentationCounts : BevSegmentationConfusion {
  void add(const torch::Tensor& predicted, const torch::Tensor& target);  // (layers, H, W): probabilities, 0/1
};

// Detection (with a detection head): the devkit's evaluation (detection_eval.hpp) in the model's
// frame, ego distances from its origin, without attributes or point counts (so without NDS:
// eval-det on infer's results file gives the full protocol).
// With train.calibrate_free_score candidates: per candidate the all-voxel confusion of the same
// forward passes at that free score (by_free_score[i] for free_scores[i]).
struct OccValidation {
  explicit OccValidation(ClassScheme scheme) : masked(scheme), all(scheme) {}
  OccupancyConfusion masked, all;
  std::vector<double> free_scores;
  std::vector<OccupancyConfusion> by_free_score;
  std::map<std::string, OccupancyConfusion> per_scene;
  BevSegmentationCounts segmentation;
  EvalBoxes detection_gt, detection_pred;
  std::optional<DetectionMetrics> detection;
  int64_t frames = 0;
  double seconds = 0.0;
};
using OccProgress = std::function<void(std::size_t done, std::size_t total)>;
OccValidation validateOccNet(OccNet& model, const OccFrameSet& set, const OccExperimentConfig& config,
                             const torch::Device& device, const OccProgress& progress = {});

// The candidate of `v.free_scores` that scores best by `objective` (FreeScoreCalibration; the
// first of equals); std::invalid_argument without candidates.
double calibratedFreeScore(const OccValidation& v, const std::string& objective);

// The predicted volume of one output row on the ground truth's grid, frame and scheme (resampled
// from the model's grid where they differ: each ground-truth voxel takes the label of the model
// voxel it lies in), at the model's free score or at `free_score`.
OccupancyVolume predictedVolume(const OccNetOutput& out, int64_t row, const OccNetConfig& model,
                                const OccupancyVolume& like);
OccupancyVolume predictedVolume(const OccNetOutput& out, int64_t row, const OccNetConfig& model,
                                const OccupancyVolume& like, double free_score);

// The detections of one output row as evaluation boxes of `sample_token`, in the model's frame
// moved by `target_from_frame` (identity: the model's frame; the frame's pose: global), at most
// heads.detection.max_boxes, with mmdetection3d's attributes. Empty without a detection head.
std::vector<DetectionBox> predictedDetections(const OccNetOutput& out, int64_t row, const OccNetConfig& model,
                                              const std::string& sample_token, const SE3& target_from_frame = SE3());

// Model checkpoints: the weights in `file` and the model config beside them in `file`.yaml, so a
// checkpoint alone rebuilds its model.
// `config` (the model's own when null) is what model.pt.yaml says: the model's, but for a
// calibrated heads.free_score.
void saveOccNetCheckpoint(OccNet& model, const std::filesystem::path& file, const OccNetConfig* config = nullptr);
// The model of a checkpoint in evaluation mode; std::runtime_error naming the file when it is
// missing, corrupt, or (with `expected`) of another model config than `expected` (the keys that differ).
OccNet loadOccNetCheckpoint(const std::filesystem::path& file, const OccNetConfig* expected = nullptr);

// train.init_from: copies into `model` every parameter and buffer of the checkpoint `file` that
// has the same name and shape, of those whose names start with one of `prefixes` (empty: all).
// Returns what it did; std::runtime_error naming the file when the checkpoint cannot be loaded or
// gives no tensor to the model.
struct OccInitReport {
  int64_t copied = 0, tensors = 0;   // of the model's (those the prefixes take)
  std::vector<std::string> fresh;    // the model's tensors the checkpoint does not have
  std::vector<std::string> reshaped; // the ones it has with another shape (kept fresh)
};
OccInitReport initializeFromCheckpoint(OccNet& model, const std::filesystem::path& file,
                                       const std::vector<std::string>& prefixes = {});

}  // namespace occloop
