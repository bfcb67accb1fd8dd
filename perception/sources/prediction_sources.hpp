#pragma once
// Sources that read a model's predictions from files (see perception_source.hpp for the formats).

#include <memory>

#include "perception/sources/perception_source.hpp"

namespace occloop {

std::unique_ptr<PerceptionSource> makePredictedBoxesSource(const SourceOptions& options);
std::unique_ptr<PerceptionSource> makePredictedOccupancySource(const SourceOptions& options);
std::unique_ptr<PerceptionSource> makePredictedSegmentationSource(const SourceOptions& options);

}  // namespace occloop
