#pragma once
// Cost terms of the sampling planner (reference.md section 5), named in a registry.
//
// Per-pose terms (safety, headway, drivable, lane_divider) clamp each pose's value to
// [0, clamp] and sum over the poses; per-trajectory terms (comfort, progress) are computed once.
// evaluate() writes the raw, unweighted value of every candidate; the planner applies weights
// and normalization.
//
//   safety        sum_fp(occ) + sum_{fp grown by margin_m}(occ) * v           (margin_m = 1)
//   headway       sum over the footprint shifted distance_m ahead of occ * drivable (distance_m = 10)
//   drivable      sum_fp(1 - drivable)                                        (the "rule" term)
//   lane_divider  sum_fp((1 - d)^2) for cells within radius_m of a divider    (radius_m = 1)
//   comfort       clamp(max|a_lat| - 3, 0, 30)^2 + clamp(max|a_lon| - 3, 0, 30)^2
//                 + clamp(max|jerk| - 1, 0, 20)^2 + curvature_rate_weight * max|dkappa/ds|,
//                 the first acceleration measured from the ego's current speed (from_ego_speed = 1),
//                 the first jerk from its current acceleration where from_ego_acceleration = 1
//                 (ST-P3: 0, the first jerk is not counted)
//   progress      -max forward distance + target_weight * distance of the end to the target
//   box_collision per pose, the obstacle boxes (moved with their velocities) that the rotated ego box
//                 intersects, checked exactly with FCL (needs PlanningInput::boxes; not a default)
//   learned_volume per pose, clamp(factor * clamp(C_k(cell of the pose), 0, volume_clamp), 0, clamp):
//                 ST-P3's learned cost volume (factor 100, volume_clamp 1000) predicted by the
//                 planner's cost_volume model (planning/costs/cost_volume.hpp)
//   speed_limit   sum over poses of max(0, v - limit_mps)^2 (not in the ST-P3 defaults; limit 13.9 m/s)
//
// Terms for driving a route (planning/costs/route_cost_terms.cpp; all but stopping are 0 for every
// candidate where the input has no route or previous plan, so they cost nothing in log replay):
//   route_tracking per pose, lateral_weight * max(0, |d| - dead_zone_m)^2 + heading_weight * e^2:
//                 d the pose's signed distance to PlanningInput::route_centreline (the lane the
//                 route uses), e its heading error to the centreline's tangent there (rad)
//                 (lateral_weight 1 /m^2, heading_weight 4 /rad^2, dead_zone_m 0)
//   wrong_side    per pose, max(0, d - lane_half_width_m)^2 for a pose left of the route's lane
//                 by d (on a two-way road, the oncoming lanes; lane_half_width_m 1.6)
//   curve_speed   per pose, max(0, v - V(s))^2, s the pose's arc length along the route and V the
//                 speed from which the ego can still brake at decel_mps2 to every curve's speed
//                 ahead: V(s) = min_{s' >= s} sqrt(lateral_accel_mps2 / kappa(s') + 2 decel_mps2
//                 (s' - s)), kappa(s') the route's heading change over s' +- window_m divided by
//                 2 window_m (lateral_accel_mps2 2.5, decel_mps2 2, window_m 4): a plan that takes a
//                 junction's turn at a speed its lateral acceleration allows
//   consistency   per pose at t_k within the previous plan's horizon, |p_k - q(t_k)|^2, q the
//                 previous plan (PlanningInput::previous_plan, linear in time from the ego at
//                 t = 0): a plan that keeps to what the ego is already doing
//   stopping      once per candidate, the obstacle cells (the last layer) in the strip of the
//                 ego's width from its front at the last pose to its stopping distance v^2 / (2
//                 decel_mps2) there (decel_mps2 3): a plan that ends too fast to stop comfortably
//                 before what it sees beyond its horizon (reads the BEV, so it works in both loops);
//                 with every_pose = 1 summed over every pose k (each with the layer of its time):
//                 at speed the last pose's strip lies mostly beyond the BEV's 50 m, the earlier
//                 poses' within it (every_pose 0)

#include <algorithm>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "core/registry/registry.hpp"
#include "planning/core/trajectory.hpp"
#include "planning/costs/cost_context.hpp"

namespace occloop {

class CostTerm {
 public:
  virtual ~CostTerm() = default;
  virtual std::string name() const = 0;
  // Raw value per candidate into `out` (resized to the number of candidates).
  virtual void evaluate(CostContext& ctx, const CandidateSet& candidates, std::vector<float>& out) const = 0;
  // Whether every value evaluate() writes for a finite input is >= 0 (NaN where the input is
  // not): a term the planner may prune candidates by (PruningSpec). Per-pose terms are, by their
  // clamp to [0, clamp].
  virtual bool nonNegative() const { return false; }
  // Declares what the term needs from the context before any evaluate() (e.g. a layer parameter).
  virtual void prepare(CostContext&) const {}
  // Raw value of one trajectory (e.g. the expert's), with the same definition.
  float evaluateOne(CostContext& ctx, const Trajectory& t, float initial_speed) const;
};

using CostTermFactory =
    std::function<std::unique_ptr<CostTerm>(const std::map<std::string, double>& params, double clamp)>;
Registry<CostTermFactory>& costTermRegistry();
void registerBuiltinCostTerms();
// The route terms into the registry (called by registerBuiltinCostTerms).
void registerRouteCostTerms(Registry<CostTermFactory>& registry);

// A per-pose cost clamped to [0, clamp], as every per-pose term clamps it (for the terms' sources).
inline float clampPoseCost(float value, double clamp) { return std::clamp(value, 0.f, static_cast<float>(clamp)); }

// How a term enters the planner: name, weight, per-pose clamp and parameters.
std::vector<std::string> costTermNames();  // built-ins included

// Bounds of a term's weight and per-pose clamp: far above any useful setting (ST-P3's largest
// weight is 5, its clamp 100), and low enough that weight x clamp summed over a trajectory's poses
// and terms stays finite in the planner's float totals.
inline constexpr double kMaxCostWeight = 1e6;
inline constexpr double kMaxCostClamp = 1e6;

struct CostTermSpec {
  std::string name;
  double weight = 1.0;
  double clamp = 100.0;
  std::map<std::string, double> params;
  template <class A>
  void visit(A& a) {
    a.required("name", name);
    a.named("name", name, "cost term", costTermNames());
    a("weight", weight, Domain::closed(0, kMaxCostWeight));
    a("clamp", clamp, Domain::openClosed(0, kMaxCostClamp));
    a("params", params);
  }
};

// The ST-P3 defaults: safety 1, headway 1, drivable (rule) 5, lane_divider 1, comfort 0.1, progress 0.5.
std::vector<CostTermSpec> defaultCostTerms();

// Throws std::invalid_argument for an unknown term or parameter (naming the term and the known ones).
std::unique_ptr<CostTerm> makeCostTerm(const CostTermSpec& spec);

}  // namespace occloop
