#pragma once
// The detection evaluation's inputs and outputs (occloop eval-det, infer): the GT boxes of a split
// from a nuScenes-layout dataroot as the devkit's load_gt and add_center_dist build them, results
// files in the nuScenes detection format (read as load_prediction checks them, in their own sample
// order), and the metrics as Markdown and JSON.
//
// GT: the key frames of the split's scenes in sample-table order, each sample's annotations in
// table order; categories the devkit does not evaluate are left out; the attribute is the
// annotation's only one ('' for none, an error for more); velocity the devkit's box_velocity (x, y);
// points LiDAR + radar. ego_dist is measured from the ego pose of the sample's LIDAR_TOP key frame,
// for GT and predictions alike.

#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "core/formats/nuscenes/dataset.hpp"
#include "perception/metrics/detection_eval.hpp"

namespace occloop {

// The devkit's ATTRIBUTE_NAMES.
extern const std::array<std::string_view, 8> kDetectionAttributes;

// The attribute mmdetection3d's nuScenes writer (BEVFormer's and OccNet's) gives a detection: by
// class and whether its speed exceeds 0.2 m/s.
std::string_view detectionAttribute(DetectionClass c, double speed);

struct DetectionGroundTruth {
  EvalBoxes boxes;
  std::unordered_map<std::string, std::vector<Box3D>> bike_racks;  // static_object.bicycle_rack, global
};
// `scenes` empty: every scene. DatasetError naming the annotation for one with two attributes.
DetectionGroundTruth loadDetectionGroundTruth(const nuscenes::Dataset& dataset, const std::vector<std::string>& scenes);

// Throws std::runtime_error naming the file (and the sample and box) for a file that cannot be read,
// lacks 'results' or 'meta', holds more than max_boxes_per_sample boxes for a sample, a box whose
// sample_token is not its key's, an unknown detection_name or attribute_name, a missing field
// (detection_score may be absent: -1, as the devkit) or a non-finite number.
EvalBoxes readDetectionResults(const std::filesystem::path& file, const DetectionEvalConfig& config);

// Sets ego_dist; std::runtime_error naming the sample token for a sample the dataset lacks.
void addCenterDistance(const nuscenes::Dataset& dataset, EvalBoxes& boxes);

// load_gt, load_prediction, add_center_dist, filter_eval_boxes (predictions, then GT) and the
// evaluation.
DetectionMetrics evaluateDetectionResults(const nuscenes::Dataset& dataset, const std::vector<std::string>& scenes,
                                          const std::filesystem::path& results, const DetectionEvalConfig& config = {});

// A results file: every sample of `boxes` in its order, with `meta` (the devkit's use_camera ...).
// std::invalid_argument for a box without a finite velocity (JSON has no NaN).
void writeDetectionResults(const std::filesystem::path& file, const EvalBoxes& boxes, const nlohmann::ordered_json& meta);

// Per-class tables in the devkit's class order and the summary (mAP, the mean TP errors, NDS).
std::string detectionMetricsMarkdown(const DetectionMetrics& metrics);
nlohmann::ordered_json detectionMetricsJson(const DetectionMetrics& metrics);

}  // namespace occloop
