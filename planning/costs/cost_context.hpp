#pragma once
// Per-call precomputation shared by the cost terms: prefix sums of the BEV layers (built lazily,
// once per plan() call, only for the layers some term asks for).

#include <optional>
#include <vector>

#include "planning/core/planning_input.hpp"
#include "planning/core/trajectory.hpp"
#include "planning/costs/footprint.hpp"

namespace occloop {

class CostContext {
 public:
  CostContext(const PlanningInput& input, const EgoFootprint& footprint);

  const PlanningInput& input() const { return input_; }
  const EgoFootprint& footprint() const { return footprint_; }
  const BevGridSpec& grid() const { return input_.bev.grid; }

  // Obstacle occupancy at the time of trajectory pose k (t = (k + 1) dt_traj), clamped to the
  // last BEV layer when the stack is shorter.
  const LayerPrefixSum& obstacle(int pose, double traj_dt);
  // Obstacle x drivable at pose k (the headway term's map).
  const LayerPrefixSum& obstacleOnDrivable(int pose, double traj_dt);
  const LayerPrefixSum& nonDrivable();
  // (1 - d)^2 for cells within `radius_m` of a divider (d in metres), else 0.
  const LayerPrefixSum& laneDividerCost(double radius_m);

  // BEV layer index of trajectory pose k.
  int layerOf(int pose, double traj_dt) const;

  // Per-call caches over one candidate set (rebuilt when another set is passed): the heading's
  // cosine and sine of every pose, and the row spans of the plain footprint at every pose, shared
  // by the terms that sum layers under it.
  struct PoseGeometry {
    std::vector<float> cos_yaw, sin_yaw;       // per pose (candidate-major)
    std::vector<RowSpan> spans;                // footprint spans of all poses
    std::vector<std::int32_t> span_begin;      // per pose, into spans; one extra at the end
  };
  const PoseGeometry& geometry(const CandidateSet& candidates);

 private:
  const PlanningInput& input_;
  EgoFootprint footprint_;
  std::vector<std::optional<LayerPrefixSum>> obstacle_, headway_;
  std::optional<LayerPrefixSum> non_drivable_;
  std::optional<LayerPrefixSum> lane_;
  double lane_radius_ = -1;
  const CandidateSet* geometry_for_ = nullptr;
  std::size_t geometry_size_ = 0;
  PoseGeometry geometry_;
};

}  // namespace occloop
