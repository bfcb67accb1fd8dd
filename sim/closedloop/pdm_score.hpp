#pragma once
// NAVSIM v1's PDM score (reference.md section 7) of one plan, made once from the logged state at
// a key frame and tracked by the controller on the bicycle model over the planner's horizon
// against the logged agents (the closed loop on logs with one replan: "PDMS@3s", our planners
// plan 3 s where NAVSIM's plan 4 s):
//   PDMS = NC x DAC x (w_ttc TTC + w_ep EP + w_c C) / (w_ttc + w_ep + w_c),  weights 5, 5, 2
// NC: no at-fault collision (0; 0.5 where only static objects were hit), DAC: the ego's box on the
// drivable area throughout, TTC: time to collision >= 0.95 s throughout, C: nuPlan's comfort
// bounds, EP: the ego's progress over the reference planner's (the PDM-like one, on the same
// window; NAVSIM's PDM-Closed proposal), 1 where neither gets `progress_threshold_m` far.

#include <string>

#include "core/config/domain.hpp"
#include "sim/closedloop/closed_loop_metrics.hpp"

namespace occloop {

struct PdmsConfig {
  double weight_ttc = 5.0, weight_progress = 5.0, weight_comfort = 2.0;
  double progress_threshold_m = 5.0;  // NAVSIM's: below it for both, EP is 1
  std::string reference_planner = "configs/planners/pdm_closed.yaml";  // EP's reference
  template <class A>
  void visit(A& a) {
    a("weight_ttc", weight_ttc, Domain::nonNegative());
    a("weight_progress", weight_progress, Domain::nonNegative());
    a("weight_comfort", weight_comfort, Domain::nonNegative());
    a("progress_threshold_m", progress_threshold_m, Domain::nonNegative());
    a("reference_planner", reference_planner);
  }
};

struct PdmScore {
  double nc = 1.0, dac = 1.0, ttc = 1.0, ep = 1.0, comfort = 1.0;
  double score = 1.0;
};

// From the metrics of the rollout (episodeMetrics) and the reference planner's progress on it.
// Throws std::invalid_argument for weights that sum to 0.
PdmScore pdmScore(const EpisodeMetrics& rollout, double reference_progress_m, const PdmsConfig& config);

}  // namespace occloop
