#pragma once
// Per-call precomputation shared by the cost terms: prefix sums of the BEV layers (built lazily,
// once per plan() call, only for the layers some term asks for).

#include <optional>
#include <vector>

#include "planning/core/planning_input.hpp"
#include "planning/core/trajectory.hpp"
#include "planning/costs/cost_volume.hpp"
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
  // Where any obstacle layer of the stack is non-zero: a rectangle over none of those cells sums
  // to 0 in every layer (one table for all poses, so it is cheap to build).
  const NonzeroCounts& obstacleCounts();
  // The static layers' sums under the plain footprint at every pose of `c`, both channels from one
  // pass over one interleaved prefix table: 1 - drivable, and the lane-divider cost (1 - d / r)^2
  // for cells within r = laneRadius() of a divider (d in metres), else 0. [k * n + p], in
  // geometry() order.
  struct StaticSums {
    std::vector<float> non_drivable, lane;
  };
  const StaticSums& staticFootprintSums(const CandidateSet& c);
  // The lane-divider cost's radius (the lane_divider term sets its own in prepare(); default 1 m).
  void setLaneRadius(double radius_m);
  double laneRadius() const { return lane_radius_; }

  // BEV layer index of trajectory pose k.
  int layerOf(int pose, double traj_dt) const;

  // Per-call cache over one candidate set (rebuilt when another set is passed): the poses in
  // time-major order with their headings' cosines and sines, so that the terms sum one BEV layer
  // over a whole time step in one batch. Within a step the poses are ordered by how many grid rows
  // the footprint covers (so that a vector of poses iterates over similar row counts):
  // position p of step k is candidate order[k * candidates + p].
  struct PoseGeometry {
    int candidates = 0, steps = 0;
    std::vector<float> x, y, cos_yaw, sin_yaw, v;  // [k * candidates + p]
    std::vector<std::int32_t> order;               // [k * candidates + p] -> candidate
    PoseBatch step(int k) const {
      const std::size_t o = static_cast<std::size_t>(k) * candidates;
      return {x.data() + o, y.data() + o, cos_yaw.data() + o, sin_yaw.data() + o, candidates};
    }
    const float* speed(int k) const { return v.data() + static_cast<std::size_t>(k) * candidates; }
    const std::int32_t* candidateOf(int k) const { return order.data() + static_cast<std::size_t>(k) * candidates; }
  };
  const PoseGeometry& geometry(const CandidateSet& candidates);
  // Every pose of a candidate set projected onto input().route_centreline (RouteProjector), at
  // CandidateSet::index(candidate, step): its signed lateral offset (left positive), heading error
  // and arc length along the line. Empty without a route. Cached per candidate set like
  // geometry(), so that the route terms project each pose once.
  struct RouteProjection {
    std::vector<float> lateral, heading_error, arc;
  };
  const RouteProjection& routeProjection(const CandidateSet& candidates);
  // The cost volume a model predicted for this input (the planner sets it before scoring; null
  // when it has no model). Not owned: it must outlive the scoring.
  void setCostVolume(const CostVolume* volume) { cost_volume_ = volume; }
  const CostVolume* costVolume() const { return cost_volume_; }

  // Drops the per-candidate-set caches (for callers that score several short-lived sets).
  void forgetCandidates();

 private:
  const PlanningInput& input_;
  EgoFootprint footprint_;
  std::vector<std::optional<LayerPrefixSum>> obstacle_, headway_;
  std::optional<NonzeroCounts> obstacle_counts_;
  std::optional<LayerPrefixSum> static_layers_;
  double lane_radius_ = 1.0;
  bool static_sums_valid_ = false;
  StaticSums static_sums_;
  const CandidateSet* geometry_for_ = nullptr;
  std::size_t geometry_size_ = 0;
  PoseGeometry geometry_;
  const CandidateSet* route_for_ = nullptr;
  std::size_t route_size_ = 0;
  RouteProjection route_;
  const CostVolume* cost_volume_ = nullptr;
};

}  // namespace occloop
