#pragma once
// Planners: one entry point, plan(input) -> Plan, named in a registry and configured by YAML.
//
//   sampling           sampler -> cost terms (+ normalization) -> argmin within the command's
//                      candidates -> refiner (the ST-P3 planner)
//   ompl_curves        the same scoring over OMPL Dubins / Reeds-Shepp candidates (a second
//                      planner family)
//   constant_velocity  keeps the current speed and yaw rate (baseline)
//   stop               brakes to a stop at a fixed deceleration (baseline)
//   pdm_closed         route centreline offsets x IDM speeds, rolled out and scored (PDM-Closed-like
//                      rule-based anchor; planning/planners/pdm_planner.hpp)
//   log_future         the logged ego's future (PlanningInput::expert_future), nuPlan's log-future
//                      planner: the reference row of a loop on logs
//
// plan() throws std::invalid_argument naming the field for a malformed input (NaN ego state,
// BEV sizes that do not match the grid).

#include <yaml-cpp/yaml.h>

#include <functional>
#include <memory>
#include <string>

#include "core/config/horizon.hpp"
#include "core/registry/registry.hpp"
#include "planning/core/planning_input.hpp"
#include "planning/core/trajectory.hpp"
#include "planning/costs/cost_terms.hpp"
#include "planning/costs/cost_volume.hpp"
#include "planning/costs/footprint.hpp"
#include "planning/costs/normalization.hpp"
#include "planning/refine/refiner.hpp"
#include "planning/sampling/trajectory_sampler.hpp"

namespace occloop {

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;
  virtual Plan plan(const PlanningInput& input) const = 0;
  // Whether plan() needs PlanningInput::route_centreline (which only the closed loop provides).
  virtual bool needsRouteCentreline() const { return false; }
  // Whether plan() needs PlanningInput::expert_future (which only loops on logs provide).
  virtual bool needsExpertFuture() const { return false; }
  // Throws std::invalid_argument naming its own keys and values when its plans would not be
  // `horizon`'s poses (a sampler's steps and dt, a baseline's, PDM's output_dt); PlanningStack
  // adds the planner file and where the horizon was set.
  virtual void checkHorizon(const Horizon& /*horizon*/) const {}
};

// `params` is the planner's YAML mapping (may be null for defaults); `source` names it in errors.
using PlannerFactory = std::function<std::unique_ptr<Planner>(const YAML::Node& params, const std::string& source)>;
Registry<PlannerFactory>& plannerRegistry();
void registerBuiltinPlanners();
std::unique_ptr<Planner> makePlanner(const std::string& name, const YAML::Node& params = YAML::Node(),
                                     const std::string& source = "<defaults>");

struct NormalizationSpec {
  std::string strategy = "none";
  std::vector<std::string> terms = {"safety"};
  template <class A>
  void visit(A& a) {
    a.named("strategy", strategy, "normalization", normalizationNames());
    a("terms", terms);
  }
};

// Branch and bound over the candidates: only the candidates the command allows are scored, and the
// listed terms (the costly ones that read the BEV grid) only on those that can still win. Every
// other term is scored on every allowed candidate; they are then taken in order of that partial
// total (a lower bound of the total: the listed terms are >= 0) in batches of first_batch,
// 2 first_batch, ..., and the rest is pruned once its bound exceeds the best total found. The
// argmin and its total are those of scoring every candidate, bit for bit (a term's value for a
// candidate does not depend on the set it is scored in: the batched sums and sines give the
// scalar path's bits, which their own tests check; a build that fuses multiply-adds in one path
// and not the other would break that, and the pruning test with it). A normalized term (a
// strategy other than "none") is scored on every candidate, since it is scaled over all of them.
// Values not computed (the listed terms of pruned candidates; the other terms of disallowed ones)
// and the totals of both are NaN. Each listed term must be non-negative (CostTerm::nonNegative,
// its weight >= 0) and not normalized by a strategy other than "none".
struct PruningSpec {
  std::vector<std::string> terms;  // empty: every term on every candidate
  int first_batch = 64;
  template <class A>
  void visit(A& a) {
    a("terms", terms);
    a("first_batch", first_batch, Domain::closed(1, 1000000));
  }
};

struct SamplingPlannerParams {
  SamplerSpec sampler;
  EgoFootprint footprint;
  std::vector<CostTermSpec> costs = defaultCostTerms();
  NormalizationSpec normalization;
  RefinerSpec refiner;
  // The model of the `learned_volume` term's cost volume (ST-P3's learned cost volume); the term
  // and the model come together.
  CostVolumeSpec cost_volume;
  // Which candidates a command allows: "thirds" (ST-P3: the thirds by final lateral offset) or
  // "final_offset" (each candidate's own final offset classified like a route's; closed loop)
  std::string command_selection = "thirds";
  PruningSpec pruning;
  template <class A>
  void visit(A& a) {
    a("sampler", sampler);
    a("footprint", footprint);
    a("costs", costs);
    a("normalization", normalization);
    a("refiner", refiner);
    a("cost_volume", cost_volume);
    a.oneOf("command_selection", command_selection, {"thirds", "final_offset"});
    a("pruning", pruning);
  }
};

class SamplingPlanner : public Planner {
 public:
  explicit SamplingPlanner(SamplingPlannerParams params);
  std::string name() const override { return params_.sampler.name == "ompl_curves" ? "ompl_curves" : "sampling"; }
  Plan plan(const PlanningInput& input) const override;
  void checkHorizon(const Horizon& horizon) const override;
  const SamplingPlannerParams& params() const { return params_; }

  // Scores given candidates (cost-weight learning; plan() without pruning): fills plan.costs with
  // every term of every candidate.
  void score(CostContext& ctx, const CandidateSet& candidates, CostBreakdown& out) const;
  // The same with params().pruning (what plan() calls): only `allowed` candidates, the pruning
  // terms only on those that can still win.
  void scorePruned(CostContext& ctx, const CandidateSet& candidates, const std::vector<int>& allowed,
                   CostBreakdown& out) const;
  // Raw (unweighted, unnormalized) value of each term for one trajectory.
  std::vector<float> rawTermValues(CostContext& ctx, const Trajectory& t, float initial_speed) const;
  // Per-term values of every candidate after normalization, before weighting: [term][candidate].
  // The planner's total is sum_t weight_t * features[t][c] (what cost-weight learning fits).
  std::vector<std::vector<float>> termFeatures(CostContext& ctx, const CandidateSet& candidates) const;
  std::vector<std::string> termNames() const;
  // The cost volume of the planner's model for `input` (null without a model); plan() sets it on
  // its CostContext, a caller of score() sets it on its own.
  std::unique_ptr<CostVolume> predictCostVolume(const PlanningInput& input) const;

 private:
  SamplingPlannerParams params_;
  std::unique_ptr<TrajectorySampler> sampler_;
  std::vector<std::unique_ptr<CostTerm>> terms_;
  std::vector<bool> normalized_;
  std::vector<bool> pruned_;  // [term]: named in params().pruning.terms
  std::vector<bool> scaled_;  // [term]: normalized by a strategy that scales it over the candidates (not "none")
  std::unique_ptr<Normalization> normalization_;
  std::unique_ptr<Refiner> refiner_;
  std::unique_ptr<CostVolumeModel> cost_volume_model_;

  // The breakdown's names, every term's values set to `values` and its time to 0; the terms
  // prepared (the start of score() and scorePruned()).
  void startScoring(CostContext& ctx, const std::vector<float>& values, CostBreakdown& out) const;
  // Term t's values on `c` into `v`, normalized and weighted; its time added to out.term_ms[t].
  void scoreTerm(CostContext& ctx, std::size_t t, const CandidateSet& c, std::vector<float>& v, CostBreakdown& out) const;
  // Candidate i's total over the terms scored for it (score()'s order of summation).
  float sumTerms(const CostBreakdown& costs, int i, bool with_pruned) const;
};

// Kinematic roll-out of constant acceleration and yaw rate from the origin (baselines, tests).
Trajectory rollOut(double v0, double accel, double yaw_rate, int steps, double dt);

}  // namespace occloop
