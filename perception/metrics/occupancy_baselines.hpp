#pragma once
// The two trivial occupancy predictors the held-out comparison sets beside the models, both fitted
// on a training split's volumes (OpenOcc labels, one grid) and predicting the same volume for
// every frame:
//
//   ground    a flat road under the ego: the z layer holding the most ground voxels (driveable
//             surface, other flat, sidewalk, terrain) in the training volumes, filled with the
//             ground class most frequent there; every other voxel free (all free without ground).
//   majority  each voxel's most frequent label over the training volumes, free included (ties:
//             the lower label), in the frames' own coordinates (the ego-centred prior).
//
// A model that does not beat both has learnt nothing a per-voxel prior does not know.

#include <string>
#include <vector>

#include "core/grid/occupancy_volume.hpp"

namespace occloop {

class OccupancyBaselineFit {
 public:
  OccupancyBaselineFit(const VoxelGridSpec& spec, VolumeFrame frame);
  // One training volume (OpenOcc scheme, the fit's grid; std::invalid_argument otherwise).
  void add(const OccupancyVolume& volume);
  std::int64_t volumes() const { return volumes_; }
  // "ground" or "majority" (std::invalid_argument naming the kinds otherwise; std::logic_error
  // before any volume).
  OccupancyVolume predict(const std::string& kind) const;

 private:
  OccupancyVolume ground() const;
  OccupancyVolume majority() const;

  VoxelGridSpec spec_;
  VolumeFrame frame_;
  int labels_;
  std::vector<std::uint32_t> counts_;  // voxel-major: counts_[voxel * labels_ + label]
  std::int64_t volumes_ = 0;
};

inline const std::vector<std::string>& occupancyBaselineKinds() {
  static const std::vector<std::string> kinds = {"ground", "majority"};
  return kinds;
}

// The ceiling of a model that predicts on a coarser grid: the ground truth resampled onto a grid of
// `coarse_dims` voxels (x, y, z) over the same range by `rule`, and back onto its own grid (each
// fine voxel takes its coarse voxel's label). A perfect model on that grid scores exactly this.
OccupancyVolume coarseOracle(const OccupancyVolume& ground_truth, const Eigen::Vector3i& coarse_dims, const ResampleRule& rule);

}  // namespace occloop
