#pragma once
// Evaluating predicted occupancy against ground truth over a dataset (occloop eval-occ): the frames
// of both sides matched by sample token, each pair added to one confusion matrix with the ground
// truth's camera mask and one without, in a named convention (occupancy_metrics.hpp), and one per
// scene for intervals over scenes.
//
// Either side is an OpenOcc v1 index JSON (its entries), or a folder holding
// <scene>/<sample_token>/labels.npz (the Occ3D layout, Occ3D or OpenOcc v2 volumes). Volumes are
// converted to the convention's class scheme: Occ3D's "others" becomes free in the openocc
// convention (counted in `others_to_free`); OpenOcc labels keep their classes in the occ3d one.
//
// With the frames' dataset (a nuScenes-layout dataroot holding the samples), two metrics more:
// RayIoU (ray_metrics.hpp; origins from the scene's LIDAR_TOP key frames, rays in the volumes'
// own grid: on Occ3D volumes the reference's numbers) and, on the frames with lidarseg labels,
// occupancy -> LiDAR segmentation mIoU in OccNet's convention (lidarseg_metrics.hpp; OpenOcc
// labels).

#include <array>
#include <cstdint>
#include <map>
#include <filesystem>
#include <functional>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/formats/nuscenes/dataset.hpp"
#include "perception/metrics/detection_eval.hpp"
#include "perception/metrics/lidarseg_metrics.hpp"
#include "perception/metrics/occupancy_metrics.hpp"
#include "perception/metrics/ray_metrics.hpp"

namespace occloop {

struct OccupancyFrame {
  std::string scene, sample_token;
  std::function<OccupancyVolume()> load;
};
// The frames of a source (see above), in the source's order; throws naming the path when it is
// neither an index nor a folder with labels.npz files.
std::vector<OccupancyFrame> listOccupancyFrames(const std::filesystem::path& source);

// Flow end-point error (m/s) over the ground truth's foreground voxels (in its camera mask where it
// has one) that the prediction also labels foreground, on frames where both carry flow.
struct FlowEndPointError {
  double sum = 0.0;
  std::int64_t voxels = 0;
  double mean() const;  // NaN without voxels
};

struct SscEvaluation {
  std::string convention;
  FlowEndPointError flow;
  std::int64_t frames = 0;
  std::int64_t others_to_free = 0;  // Occ3D "others" voxels made free (openocc convention)
  OccupancyConfusion camera_mask, all_voxels;
  std::map<std::string, OccupancyConfusion> per_scene;  // camera mask, by the ground truth's scene
  std::optional<RayIoUAccumulator> rays;      // with a dataset
  std::optional<LidarSegFromOccupancy> lidarseg;  // with a dataset
  std::int64_t lidarseg_frames = 0;
  // With boxes: the boxes voxelized on each ground-truth frame (irregular_objects.hpp) against it.
  std::optional<OccupancyConfusion> boxes_camera_mask, boxes_all_voxels;
  std::string boxes_source;
  explicit SscEvaluation(const std::string& conv)
      : convention(conv), camera_mask(sscConventionScheme(conv)), all_voxels(sscConventionScheme(conv)) {}
};

// Boxes to voxelize beside the prediction (the irregular-object study): by sample token, global frame.
struct SscBoxes {
  EvalBoxes boxes;
  double min_score = 0.3;  // detections below are left out; ground-truth boxes (score -1) never are
  std::string source;      // what they are, for the report ("annotations", a results file)
};

// Every ground-truth frame must have a prediction (an error lists the first missing tokens);
// predictions of other samples are ignored.
// `dataset` (may be null) has the frames' samples: std::invalid_argument names a token it lacks.
// `boxes` (may be null; needs the dataset) adds the boxes' confusion matrices.
SscEvaluation evaluateSsc(const std::filesystem::path& ground_truth, const std::filesystem::path& prediction,
                          const std::string& convention, const nuscenes::Dataset* dataset = nullptr,
                          const SscBoxes* boxes = nullptr);

// 95% intervals over scenes of the camera-mask mIoU, foreground mIoU and IoU_geo: the scenes are
// drawn with replacement `resamples` times (seeded), their matrices summed and the metric taken,
// the 2.5 % and 97.5 % quantiles reported (frames of one scene, which are not independent, move
// together). NaN with fewer than two scenes.
struct SscSceneIntervals {
  std::array<double, 2> miou{}, foreground_miou{}, iou_geo{};
  std::size_t scenes = 0;
  int resamples = 0;
};
inline constexpr int kSscSceneResamples = 1000;
SscSceneIntervals sceneIntervals(const SscEvaluation& e, int resamples = kSscSceneResamples, std::uint64_t seed = 0);

// One prediction (A) against another (B) on the same ground truth, paired by scene: the
// differences A - B of the camera-mask mIoU, foreground mIoU and IoU_geo over all frames, their 95%
// intervals from `resamples` seeded draws of the scenes with replacement, each draw summing the
// same scenes' matrices for A and for B (a scene hard for both moves both), and the number of
// scenes where A's mIoU / IoU_geo is the higher. std::invalid_argument when A and B differ in
// convention or scenes. NaN intervals with fewer than two scenes.
struct SscPairedComparison {
  double miou = 0.0, foreground_miou = 0.0, iou_geo = 0.0;
  std::array<double, 2> miou_ci{}, foreground_miou_ci{}, iou_geo_ci{};
  std::size_t scenes = 0, miou_higher = 0, iou_geo_higher = 0;
  int resamples = 0;
  std::uint64_t seed = 0;
};
SscPairedComparison comparePaired(const SscEvaluation& a, const SscEvaluation& b, int resamples = kSscSceneResamples,
                                  std::uint64_t seed = 0);

// Per-class IoU with and without the camera mask, mIoU, foreground mIoU and IoU_geo (x 100), the
// intervals over scenes and each scene's numbers.
nlohmann::ordered_json toJson(const SscEvaluation& e);
std::string toMarkdown(const SscEvaluation& e);
// The comparison with B, named `against` (x 100).
nlohmann::ordered_json toJson(const SscPairedComparison& c);
std::string toMarkdown(const SscPairedComparison& c, const std::string& against);

}  // namespace occloop
