#pragma once
// Semantic scene completion metrics (reference.md section 4): a confusion matrix over the labels
// of a class scheme, accumulated over all frames (one matrix for the dataset, as the reference
// code does), with per-class IoU, mIoU and geometric IoU in two named conventions that give the
// same numbers as their reference code on the same input, quirks included:
//
//  - "openocc": OccNet's SSCMetrics (OpenOcc v1, 16 classes + free 16). The IoU of class c is
//    TP / (TP + FP + FN + 1e-6); mIoU is the plain mean over the 16 classes, so a class absent
//    from both ground truth and prediction counts as 0 and stays in the mean. IoU_geo is occupied
//    (any class) vs free; 0 when no voxel is occupied in both. Foreground mIoU: classes 0-9.
//  - "occ3d": Occ3D's Metric_mIoU (18 labels, free 17). The IoU of class c is TP / (TP + FP + FN),
//    NaN for 0 / 0; mIoU is the nanmean over labels 0-16 ("others" included), so an absent class
//    is left out. The Occ3D code has no geometric IoU; geometricIoU() gives the openocc formula on
//    Occ3D labels under the name "geometric".
//
// Voxels outside the ground truth's camera mask (OpenOcc v1's _occ_invalid voxels, Occ3D's
// mask_camera) are left out of both ground truth and prediction when the mask is used.
// Values are fractions (0-1); reports print them x 100 as the papers do.

#include <cstdint>
#include <string>
#include <vector>

#include "core/grid/occupancy_volume.hpp"

namespace occloop {

// OccNet's SSCMetrics: the IoU of a class is diag / (row + col - diag + 1e-6).
inline constexpr double kOpenOccEpsilon = 1e-6;

// "openocc" or "occ3d"; throws std::invalid_argument naming the known ones otherwise.
ClassScheme sscConventionScheme(const std::string& convention);

class OccupancyConfusion {
 public:
  explicit OccupancyConfusion(ClassScheme scheme);

  // Adds one frame. Both volumes must share grid and scheme; voxels outside the ground truth's
  // camera mask are skipped when it has one and `use_camera_mask` is set.
  void add(const OccupancyVolume& prediction, const OccupancyVolume& ground_truth,
           bool use_camera_mask = true);

  // Adds another matrix of the same scheme (std::invalid_argument otherwise): the frames of both.
  OccupancyConfusion& operator+=(const OccupancyConfusion& other);

  ClassScheme scheme() const { return scheme_; }
  std::int64_t count(int gt_label, int pred_label) const { return matrix_[gt_label * n_ + pred_label]; }
  // The label's IoU in the convention (see above): openocc with its epsilon, occ3d NaN for 0 / 0.
  double iou(int label, const std::string& convention) const;
  // The labels a convention averages: 0-15 (openocc) or 0-16 (occ3d).
  std::vector<int> averagedLabels(const std::string& convention) const;
  double meanIoU(const std::string& convention) const;
  // Mean over the foreground classes (openocc 0-9, occ3d 1-10), in the convention's averaging.
  double foregroundMeanIoU(const std::string& convention) const;
  // Occupied-vs-free IoU; 0 when no voxel is occupied in both.
  double geometricIoU() const;
  // Predicted occupied voxels / ground-truth occupied voxels (a label set's density against the
  // exact one); NaN when the ground truth has none.
  double relativeDensity() const;
  std::int64_t voxelsCounted() const { return counted_; }

 private:
  void requireConvention(const std::string& convention) const;
  double meanOf(const std::vector<int>& labels, const std::string& convention) const;

  ClassScheme scheme_;
  int n_;
  std::vector<std::int64_t> matrix_;  // gt-major
  std::int64_t counted_ = 0;
};

}  // namespace occloop
