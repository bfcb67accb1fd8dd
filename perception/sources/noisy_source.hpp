#pragma once
// Perception noise models as sources: a ground-truth source with its output perturbed, so that
// the sensitivity of each representation can be measured without a trained model. Rows that use
// one are labelled "noisy GT (<model>)", never "pred".
//
//   boxes:         drop each box with probability `drop`; jitter centres by N(0, position_sigma_m)
//                  in x and y and headings by N(0, yaw_sigma_rad); add Poisson(`false_positives`)
//                  spurious parked cars on random cells within `false_positive_range_m`
//   occupancy:     morphological dilation (`dilate` > 0) or erosion (`erode` > 0) of the obstacle
//                  voxels (foreground, manmade, vegetation) in x-y by that many voxels, dilated
//                  voxels taking the label and flow of the voxel they grew from
//   segmentation:  the same dilation / erosion on every obstacle layer
// Every draw comes from a generator seeded with `seed` and the sample token, so a sample's noise is
// the same in every run and for every row that uses the same model.

#include <cstdint>
#include <memory>
#include <string>

#include "core/config/domain.hpp"
#include "perception/sources/perception_source.hpp"

namespace occloop {

struct NoiseModel {
  std::string name;  // the label in "noisy GT (<name>)"; empty: derived from the parameters
  double drop = 0.0;
  double position_sigma_m = 0.0;
  double yaw_sigma_rad = 0.0;
  double false_positives = 0.0;  // mean count per frame
  double false_positive_range_m = 30.0;
  int dilate = 0;  // voxels (occupancy) or cells (segmentation)
  int erode = 0;
  std::uint64_t seed = 0;

  bool active() const {
    return drop > 0 || position_sigma_m > 0 || yaw_sigma_rad > 0 || false_positives > 0 || dilate > 0 || erode > 0;
  }
  std::string label() const;  // name, or e.g. "drop 20%, 0.5 m"

  template <class A>
  void visit(A& a) {
    a("name", name);
    a("drop", drop, Domain::fraction());
    a("position_sigma_m", position_sigma_m, Domain::nonNegative());
    a("yaw_sigma_rad", yaw_sigma_rad, Domain::nonNegative());
    a("false_positives", false_positives, Domain::closed(0, 1000));
    a("false_positive_range_m", false_positive_range_m, Domain::positive());
    a("dilate", dilate, Domain::closed(0, 100));
    a("erode", erode, Domain::closed(0, 100));
    a("seed", seed);
  }
};

// Throws std::invalid_argument for out-of-range parameters (probabilities outside [0, 1],
// negative sigmas or counts, dilate and erode together).
std::unique_ptr<PerceptionSource> makeNoisySource(std::unique_ptr<PerceptionSource> base, NoiseModel model);

}  // namespace occloop
