#pragma once
// Sources that read a model's predictions from files (see perception_source.hpp for the formats).

#include <array>
#include <memory>

#include "core/geometry/transform.hpp"
#include "core/grid/voxel_grid.hpp"
#include "perception/sources/perception_source.hpp"

namespace occloop {

std::unique_ptr<PerceptionSource> makePredictedBoxesSource(const SourceOptions& options);
std::unique_ptr<PerceptionSource> makePredictedOccupancySource(const SourceOptions& options);
std::unique_ptr<PerceptionSource> makePredictedSegmentationSource(const SourceOptions& options);

// A model's BEV segmentation as a scene estimate's: `layers` are the probabilities of drivable
// area, lane divider, vehicle and pedestrian on `grid` (cell index BevGridSpec::flatIndex), in a
// frame that `ego_from_frame` maps into the ego frame. Each planning-grid cell takes the model
// cell its centre falls in (nearest); a layer counts where its probability reaches `threshold`;
// the obstacle layer (vehicle or pedestrian) is the present, held at every future step (the
// model predicts no motion).
BevSegmentation segmentationFromLayers(const std::array<const float*, 4>& layers, const BevGridSpec& grid,
                                       const SE3& ego_from_frame, double threshold);

}  // namespace occloop
