#pragma once
// BEV segmentation IoU (the OccNet paper's BEV segmentation task; eval-occ --segmentation, and
// train-occ's validation): per layer (drivable area, lane divider, vehicle, pedestrian) the cells
// predicted (probability >= 0.5) and labelled, summed over every frame, IoU = intersection / union
// for the dataset; NaN for a layer neither side has in any frame.
//
// Labels of a key frame (what train-occ learns): drivable area and lane dividers rasterized from
// the location's map expansion (zeros without one), vehicle and pedestrian box footprints.

#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/formats/nuscenes/dataset.hpp"
#include "core/formats/nuscenes/map_expansion.hpp"
#include "core/geometry/box.hpp"
#include "core/geometry/transform.hpp"
#include "core/grid/voxel_grid.hpp"

namespace occloop {

inline constexpr int kBevSegmentationLayers = 4;
inline constexpr double kBevSegmentationThreshold = 0.5;

class BevSegmentationConfusion {
 public:
  // One frame's layer: `predicted` probabilities and `target` 0/1 of equal size.
  void add(int layer, const std::vector<float>& predicted, const std::vector<float>& target);
  // Per layer added so far (0 .. the highest layer added).
  std::vector<double> iou() const;
  const std::vector<double>& intersection() const { return intersection_; }
  const std::vector<double>& unions() const { return union_; }

 private:
  std::vector<double> intersection_, union_;
};

// The labels of one key frame on `grid` in a frame whose pose is `global_from_frame`, `boxes` in
// that frame, `map` null for none.
std::array<std::vector<float>, kBevSegmentationLayers> bevSegmentationLabels(const nuscenes::MapExpansion* map,
                                                                             const SE3& global_from_frame,
                                                                             const std::vector<Box3D>& boxes,
                                                                             const BevGridSpec& grid);

struct BevSegmentationEvaluation {
  BevSegmentationConfusion confusion;
  std::int64_t frames = 0;
  std::vector<std::string> layers;  // names, in the confusion's order
};
// The predictions of a BEV segmentation index (infer's segmentation/index.json) against the labels
// of `dataset`'s samples, on the index's grid and frame. std::invalid_argument naming a sample the
// dataset lacks; FormatError from the files.
BevSegmentationEvaluation evaluateBevSegmentation(const nuscenes::Dataset& dataset, const std::filesystem::path& index_json);

// IoU per layer (x 100; null for NaN) and a Markdown section.
nlohmann::ordered_json toJson(const BevSegmentationEvaluation& e);
std::string toMarkdown(const BevSegmentationEvaluation& e);

}  // namespace occloop
