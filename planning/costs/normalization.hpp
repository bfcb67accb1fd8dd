#pragma once
// Normalization of a cost term across representations (the OccNet paper: occupancy maps carry far
// more background than box maps, so their safety costs live on another scale). By name:
//   none     values unchanged
//   max      divided by the largest value any candidate attains on this map (so <= 1)
//   density  divided by the occupied fraction of the ego's reachable area (the cells inside the
//            bounding box of every candidate pose, grown by the footprint), at the first pose's layer
//   rank     replaced by the candidate's rank among all candidates, scaled to [0, 1] (ties share
//            their mean rank)

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/registry/registry.hpp"
#include "planning/core/trajectory.hpp"
#include "planning/costs/cost_context.hpp"

namespace occloop {

class Normalization {
 public:
  virtual ~Normalization() = default;
  virtual std::string name() const = 0;
  virtual void apply(CostContext& ctx, const CandidateSet& candidates, std::vector<float>& values) const = 0;
};

using NormalizationFactory = std::function<std::unique_ptr<Normalization>()>;
Registry<NormalizationFactory>& normalizationRegistry();
void registerBuiltinNormalizations();
std::unique_ptr<Normalization> makeNormalization(const std::string& name);
std::vector<std::string> normalizationNames();  // built-ins included

// The occupied fraction of the reachable area used by "density" (exposed for tests and reports).
double reachableOccupiedFraction(CostContext& ctx, const CandidateSet& candidates);

}  // namespace occloop
