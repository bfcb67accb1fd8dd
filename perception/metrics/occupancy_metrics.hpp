#pragma once
// Semantic scene completion metrics (reference.md section 4): a confusion matrix over the labels
// of a class scheme, accumulated over frames, with per-class IoU, mIoU and geometric IoU.
//
// Conventions by name:
//  - "openocc": mIoU over the 16 semantic classes, camera-visible voxels where the ground truth
//    has a camera mask.
//  - "occ3d": mIoU over labels 0-16 (others included), nanmean, on mask_camera voxels.

#include <cstdint>
#include <string>
#include <vector>

#include "core/grid/occupancy_volume.hpp"

namespace occloop {

class OccupancyConfusion {
 public:
  explicit OccupancyConfusion(ClassScheme scheme);

  // Adds one frame. Both volumes must share grid and scheme; voxels outside the ground truth's
  // camera mask are skipped when it has one and `use_camera_mask` is set.
  void add(const OccupancyVolume& prediction, const OccupancyVolume& ground_truth, bool use_camera_mask = true);

  std::int64_t count(int gt_label, int pred_label) const { return matrix_[gt_label * n_ + pred_label]; }
  // TP / (TP + FP + FN) of one label; NaN when the label appears in neither.
  double iou(int label) const;
  // Mean over the semantic classes of the convention ("openocc" or "occ3d"), ignoring NaN.
  double meanIoU(const std::string& convention = "openocc") const;
  // Occupied-vs-free IoU.
  double geometricIoU() const;
  std::int64_t voxelsCounted() const { return counted_; }

 private:
  ClassScheme scheme_;
  int n_;
  std::vector<std::int64_t> matrix_;  // gt-major
  std::int64_t counted_ = 0;
};

}  // namespace occloop
