#pragma once
// NAVSIM's scores of the rollouts of PDMS on logs (pdm_score.hpp): per key-frame window the
// reference planner's progress (EP) and the logged driver's own terms (EPDMS's human filter), and
// each row's rollout from the key frame before (EC), re-run where a
// resumed run has not got it, so a resumed run scores as an uninterrupted one.

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/closedloop/closed_loop_runner.hpp"
#include "sim/closedloop/log_episode.hpp"
#include "sim/closedloop/pdm_score.hpp"

namespace occloop {

class PdmsScorer {
 public:
  // A stack's rollout in a window (the loop on logs with one plan); nullopt where the stack cannot
  // run in that window (its occupancy labels leave a key frame out).
  using Rollout = std::function<std::optional<EpisodeResult>(const LoggedScene&, const LogWindow&, const PlanningStack&)>;
  // Its two planners, config.reference_planner (EP's reference) and config.human_planner (the
  // logged driver's rollout), plan `horizon` (set by `horizon_source`) on logs and must run in
  // every window; `window_s` is the windows' length (the key frames' windows are found again by
  // it). Throws ConfigError for EPDMS weights that sum to 0 or a planner file that does not load.
  PdmsScorer(const PdmsConfig& config, const ScoringConfig& scoring, const Horizon& horizon,
             const std::string& horizon_source, double window_s, Rollout rollout);

  // The PDMS and EPDMS of row `row`'s rollout `ep` (its stack `stack`) in window `w` of `scene`: the
  // results line's "pdms" and "epdms" objects, and its score (the PDMS).
  struct Scored {
    PdmScore v1;
    EpdmScore v2;
    nlohmann::json pdms, epdms;
  };
  Scored score(std::size_t row, const PlanningStack& stack, const LoggedScene& scene, const LogWindow& w,
               const EpisodeResult& ep);

 private:
  struct WindowReference {
    std::string window;
    double progress_m = 0.0;          // the reference planner's
    std::vector<StepState> history;   // the logged past (HC), the same for every row
    EpdmScore human;                  // the logged driver's terms
  };
  const WindowReference& reference(const LoggedScene& scene, const LogWindow& w);
  EpisodeResult required(const LoggedScene& scene, const LogWindow& w, const PlanningStack& stack) const;
  EpdmScore terms(const PdmScore& v1, const LoggedScene& scene, const EpisodeResult& ep,
                  const std::vector<StepState>& history, const std::vector<StepState>* previous,
                  double previous_offset_s) const;
  // The window of the key frame before `w` (within previous_max_s), if any.
  std::optional<LogWindow> previousWindow(const LoggedScene& scene, const LogWindow& w) const;

  PdmsConfig config_;
  ScoringConfig scoring_;
  PlanningStack reference_stack_, human_stack_;
  double window_s_;
  Rollout rollout_;
  std::optional<WindowReference> reference_;
  std::map<std::size_t, std::pair<std::string, std::vector<StepState>>> last_;  // by row: window, steps
};

}  // namespace occloop
