#include "sim/closedloop/pdms_scorer.hpp"

#include <cmath>
#include <stdexcept>

#include "core/config/yaml_config.hpp"

#include "core/vehicle/vehicle_params.hpp"

namespace occloop {

namespace {

PipelineConfig plannerOnLogs(const std::string& planner_file) {
  PipelineConfig p;
  p.planner = planner_file;
  return p;
}

nlohmann::json orNull(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

nlohmann::json epdmsJson(const EpdmScore& s) {
  return {{"nc", s.nc}, {"dac", s.dac}, {"ddc", orNull(s.ddc)}, {"ep", s.ep}, {"ttc", s.ttc}, {"lk", s.lk},
          {"hc", s.hc}, {"ec", orNull(s.ec)}, {"score", s.score}, {"score_unfiltered", s.score_unfiltered}};
}

}  // namespace

PdmsScorer::PdmsScorer(const PdmsConfig& config, const ScoringConfig& scoring, const Horizon& horizon,
                       const std::string& horizon_source, double window_s, Rollout rollout)
    : config_(config), scoring_(scoring),
      reference_stack_(plannerOnLogs(config.reference_planner), kLoopOnLogs, horizon, horizon_source),
      human_stack_(plannerOnLogs(config.human_planner), kLoopOnLogs, horizon, horizon_source), window_s_(window_s),
      rollout_(std::move(rollout)) {
  const EpdmsConfig& v = config.v2;
  if (!(config.weight_progress + config.weight_ttc + v.weight_lane_keeping + v.weight_history_comfort > 0)) {
    throw ConfigError("pdms: the weights of EPDMS's weighted terms (progress, TTC, lane keeping, history comfort) sum to 0");
  }
}

EpisodeResult PdmsScorer::required(const LoggedScene& scene, const LogWindow& w, const PlanningStack& stack) const {
  std::optional<EpisodeResult> r = rollout_(scene, w, stack);
  if (!r) throw std::logic_error(w.name + ": the PDMS reference planners must run in every window");
  return std::move(*r);
}

std::optional<LogWindow> PdmsScorer::previousWindow(const LoggedScene& scene, const LogWindow& w) const {
  std::optional<LogWindow> before;
  for (const auto& k : scene.keyFrameWindows(window_s_)) {
    if (k.start_s < w.start_s - 1e-9 && w.start_s - k.start_s <= config_.v2.previous_max_s + 1e-9) before = k;
  }
  return before;
}

EpdmScore PdmsScorer::terms(const PdmScore& v1, const LoggedScene& scene, const EpisodeResult& ep,
                            const std::vector<StepState>& history, const std::vector<StepState>* previous,
                            double previous_offset_s) const {
  const double wheelbase = egoVehicle().wheelbase;
  const RouteLanes* l = scene.routeLanes();
  const std::optional<double> ec =
      previous ? extendedComfort(*previous, ep.steps, previous_offset_s, config_.v2, wheelbase) : std::nullopt;
  return epdmTerms(v1, drivingDirectionCompliance(ep.steps, l, config_.v2), laneKeeping(ep.steps, l, config_.v2),
                   historyComfort(history, ep.steps, scoring_, wheelbase), ec);
}

const PdmsScorer::WindowReference& PdmsScorer::reference(const LoggedScene& scene, const LogWindow& w) {
  if (reference_ && reference_->window == w.name) return *reference_;
  WindowReference r;
  r.window = w.name;
  r.progress_m = required(scene, w, reference_stack_).metrics.progress_m;
  r.history = scene.loggedStates(w.start_s, config_.v2.history_s, egoVehicle().wheelbase);
  const EpisodeResult human = required(scene, w, human_stack_);
  r.human = terms(pdmScore(human.metrics, r.progress_m, config_), scene, human, r.history, nullptr, 0.0);
  reference_ = std::move(r);
  return *reference_;
}

PdmsScorer::Scored PdmsScorer::score(std::size_t row, const PlanningStack& stack, const LoggedScene& scene,
                                     const LogWindow& w, const EpisodeResult& ep) {
  const WindowReference& ref = reference(scene, w);
  Scored s;
  s.v1 = pdmScore(ep.metrics, ref.progress_m, config_);
  const std::optional<LogWindow> before = previousWindow(scene, w);
  const std::vector<StepState>* previous = nullptr;  // none where the row could not run the window before
  std::optional<EpisodeResult> rerun;
  if (before) {
    const auto last = last_.find(row);
    if (last != last_.end() && last->second.first == before->name) {
      previous = &last->second.second;
    } else if ((rerun = rollout_(scene, *before, stack))) {
      previous = &rerun->steps;
    }
  }
  s.v2 = epdmScore(terms(s.v1, scene, ep, ref.history, previous, previous ? w.start_s - before->start_s : 0.0), &ref.human,
                   config_);
  last_[row] = {w.name, ep.steps};  // after its use: `previous` may point into it
  s.pdms = {{"nc", s.v1.nc}, {"dac", s.v1.dac}, {"ttc", s.v1.ttc}, {"ep", s.v1.ep}, {"comfort", s.v1.comfort},
            {"reference_progress_m", ref.progress_m}};
  s.epdms = epdmsJson(s.v2);
  s.epdms["human"] = {{"nc", ref.human.nc}, {"dac", ref.human.dac}, {"ddc", orNull(ref.human.ddc)}, {"ttc", ref.human.ttc},
                      {"lk", ref.human.lk}};
  return s;
}

}  // namespace occloop
