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
//
// NAVSIM v2's extended score (navsim's pdm_scorer, v2), on the same rollout:
//   EPDMS = NC x DAC x DDC x (5 EP + 5 TTC + 2 LK + 2 HC + 2 EC) / 16
// DDC (driving direction): the ego centre's displacement while it is off the route (the lanes,
// lane connectors and road blocks the logged ego drove; steps in an intersection not counted),
// summed over each step and the `direction_window_s` / 0.1 s steps before it (NAVSIM's slice); the most < 2 m: 1, < 6 m: 0.5, else 0. LK (lane keeping): 0 once the ego
// centre is more than `lane_keeping_m` from the route's centreline for `lane_keeping_s` on end
// (intersection steps neither count nor break the run). HC (history comfort): nuPlan's comfort
// over the logged past (`history_s`, 0.1 s apart) followed by the rollout (1 without a past). EC
// (extended comfort): against the same row's rollout from the key frame before (at most
// `previous_max_s` earlier), the RMS over their shared time of the differences of acceleration
// magnitude, jerk magnitude, yaw rate and yaw acceleration, all within their bounds: 1, else 0;
// without a rollout before, EC's weight is left out (/14), as NAVSIM's one-stage run does.
// Traffic-light compliance is not scored: nuScenes' map expansion has light positions, no states.
// The human penalty filter: where the logged driver's own rollout (the logged future, tracked)
// scores 0 on NC, DAC, DDC, TTC or LK, that term is 1 for every row (`human_filter`); NAVSIM's
// released aggregate does not apply its filter to the score (only to the per-term columns), which
// `score_unfiltered` gives.

#include <optional>
#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "core/formats/nuscenes/map_expansion.hpp"
#include "sim/closedloop/closed_loop_metrics.hpp"
#include "sim/closedloop/episode_setting.hpp"

namespace occloop {

// NAVSIM v2's constants (EPDMS).
struct EpdmsConfig {
  double weight_lane_keeping = 2.0, weight_history_comfort = 2.0, weight_extended_comfort = 2.0;
  double direction_window_s = 1.0, direction_ok_m = 2.0, direction_max_m = 6.0;
  double lane_keeping_m = 0.5, lane_keeping_s = 2.0;
  double history_s = 1.5;  // NAVSIM's four past frames at 2 Hz
  double previous_max_s = 0.55;
  // RMS bounds of EC: m/s^2, m/s^3, rad/s, rad/s^2
  double max_accel_rms = 0.7, max_jerk_rms = 0.5, max_yaw_rate_rms = 0.1, max_yaw_accel_rms = 0.1;
  bool human_filter = true;
  template <class A>
  void visit(A& a) {
    a("weight_lane_keeping", weight_lane_keeping, Domain::nonNegative());
    a("weight_history_comfort", weight_history_comfort, Domain::nonNegative());
    a("weight_extended_comfort", weight_extended_comfort, Domain::nonNegative());
    a("direction_window_s", direction_window_s, Domain::positive());
    a("direction_ok_m", direction_ok_m, Domain::nonNegative());
    a("direction_max_m", direction_max_m, Domain::nonNegative());
    a("lane_keeping_m", lane_keeping_m, Domain::nonNegative());
    a("lane_keeping_s", lane_keeping_s, Domain::positive());
    a("history_s", history_s, Domain::nonNegative());
    a("previous_max_s", previous_max_s, Domain::positive());
    a("max_accel_rms", max_accel_rms, Domain::nonNegative());
    a("max_jerk_rms", max_jerk_rms, Domain::nonNegative());
    a("max_yaw_rate_rms", max_yaw_rate_rms, Domain::nonNegative());
    a("max_yaw_accel_rms", max_yaw_accel_rms, Domain::nonNegative());
    a("human_filter", human_filter);
  }
};

struct PdmsConfig {
  double weight_ttc = 5.0, weight_progress = 5.0, weight_comfort = 2.0;
  double progress_threshold_m = 5.0;  // NAVSIM's: below it for both, EP is 1
  std::string reference_planner = "configs/planners/pdm_closed.yaml";  // EP's reference
  std::string human_planner = "configs/planners/log_future.yaml";      // EPDMS's human filter
  EpdmsConfig v2;
  template <class A>
  void visit(A& a) {
    a("human_planner", human_planner);
    a("v2", v2);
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

// The ego's body centre at each step (NAVSIM's ego centre).
std::vector<Eigen::Vector2d> bodyCentres(const std::vector<StepState>& steps);

// DDC (see the header's comment); `lanes` null: not measured (nullopt).
std::optional<double> drivingDirectionCompliance(const std::vector<StepState>& steps, const RouteLanes* lanes,
                                                 const EpdmsConfig& config);
// LK (see the header's comment); `lanes` null: no step counts as an intersection.
double laneKeeping(const std::vector<StepState>& steps, const RouteLanes* lanes, const EpdmsConfig& config);
// HC: nuPlan's comfort of `history` followed by `rollout` (1 where `history` holds at most one
// state, the one the rollout starts from: no past).
double historyComfort(const std::vector<StepState>& history, const std::vector<StepState>& rollout,
                      const ScoringConfig& scoring, double wheelbase);
// EC: `current` against `previous`, which started `offset_s` earlier (nullopt where they share
// fewer than two steps).
std::optional<double> extendedComfort(const std::vector<StepState>& previous, const std::vector<StepState>& current,
                                      double offset_s, const EpdmsConfig& config, double wheelbase);

struct EpdmScore {
  double nc = 1.0, dac = 1.0, ep = 1.0, ttc = 1.0, lk = 1.0, hc = 1.0;
  std::optional<double> ddc, ec;  // nullopt: not measured (DDC's factor 1, EC's weight left out)
  double score = 1.0;             // with the human filter where configured
  double score_unfiltered = 1.0;  // the same terms before the filter (NAVSIM's released aggregate)
};
// The terms of a rollout before any filter (score and score_unfiltered alike).
EpdmScore epdmTerms(const PdmScore& v1, std::optional<double> ddc, double lk, double hc, std::optional<double> ec);
// `agent`'s terms with the human filter of `human` (the logged driver's terms) applied, if
// configured, and both scores. Throws std::invalid_argument for weights that sum to 0.
EpdmScore epdmScore(EpdmScore agent, const EpdmScore* human, const PdmsConfig& config);

}  // namespace occloop
