#pragma once
// The OccNet paper's study of irregular objects (reference.md section 3, "detection vs occupancy
// on irregular objects"): boxes voxelized onto the occupancy grid against the true occupancy,
// scored by the IoU of truck, trailer and construction vehicle and their mean, beside an
// occupancy prediction's IoU of the same classes. A box holds a voxel when the voxel's centre lies
// inside it (the box test of the nuScenes devkit, faces included).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/classes/class_tables.hpp"
#include "core/grid/occupancy_volume.hpp"
#include "perception/metrics/detection_eval.hpp"
#include "perception/metrics/occupancy_metrics.hpp"

namespace occloop {

inline constexpr std::array<std::uint8_t, 3> kIrregularClasses = {openocc::kTruck, openocc::kTrailer,
                                                                  openocc::kConstructionVehicle};

// The boxes (global frame) voxelized on `spec` in OpenOcc classes: every voxel whose centre lies in
// a box takes its class, a later box over an earlier one; everything else free. Detections scored
// below `min_score` are left out (ground-truth boxes, score -1, never are).
OccupancyVolume voxelizeBoxes(const std::vector<DetectionBox>& boxes, const SE3& volume_from_global,
                              const VoxelGridSpec& spec, VolumeFrame frame, double min_score);

struct IrregularObjectScores {
  std::array<double, 3> iou{};  // truck, trailer, construction vehicle
  double miou = 0.0;
  double car = 0.0;  // a regular object's IoU, for reference
};
// The three classes' IoU in the convention's formula (occupancy_metrics.hpp) from a confusion
// matrix of either class scheme, and their mean (nanmean in the occ3d convention).
IrregularObjectScores irregularObjectScores(const OccupancyConfusion& confusion, const std::string& convention);

}  // namespace occloop
