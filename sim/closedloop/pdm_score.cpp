#include "sim/closedloop/pdm_score.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/formats/format_error.hpp"
#include "sim/closedloop/traffic_backend.hpp"

namespace occloop {

PdmScore pdmScore(const EpisodeMetrics& m, double reference_progress_m, const PdmsConfig& c) {
  const double weights = c.weight_ttc + c.weight_progress + c.weight_comfort;
  if (!(weights > 0)) throw std::invalid_argument("pdms: the weights of TTC, progress and comfort sum to 0");
  PdmScore s;
  const bool hard = m.at_fault_by_kind.count("vehicle") && m.at_fault_by_kind.at("vehicle") > 0;
  const bool vru = m.at_fault_by_kind.count("vru") && m.at_fault_by_kind.at("vru") > 0;
  const bool static_only = m.at_fault_by_kind.count("static") && m.at_fault_by_kind.at("static") > 0;
  s.nc = hard || vru ? 0.0 : static_only ? 0.5 : 1.0;
  s.dac = m.drivable_compliant ? 1.0 : 0.0;
  s.ttc = m.subscores.count("time_to_collision") ? m.subscores.at("time_to_collision") : 1.0;
  s.comfort = m.comfortable ? 1.0 : 0.0;
  const double most = std::max(m.progress_m, reference_progress_m);
  s.ep = most < c.progress_threshold_m ? 1.0 : std::clamp(m.progress_m / most, 0.0, 1.0);
  s.score = s.nc * s.dac * (c.weight_ttc * s.ttc + c.weight_progress * s.ep + c.weight_comfort * s.comfort) / weights;
  return s;
}

}  // namespace occloop

namespace occloop {

namespace {

double rms(const std::vector<double>& a, const std::vector<double>& b, std::size_t a_from, std::size_t n) {
  double sum = 0.0;
  for (std::size_t k = 0; k < n; ++k) sum += (a[a_from + k] - b[k]) * (a[a_from + k] - b[k]);
  return n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

}  // namespace

std::vector<Eigen::Vector2d> bodyCentres(const std::vector<StepState>& steps) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& s : steps) out.push_back(bodyCentre(s.ego));
  return out;
}

std::optional<double> drivingDirectionCompliance(const std::vector<StepState>& steps, const RouteLanes* lanes,
                                                 const EpdmsConfig& c) {
  if (!lanes) return std::nullopt;
  const std::vector<Eigen::Vector2d> centres = bodyCentres(steps);
  std::vector<double> oncoming(centres.size(), 0.0);
  for (std::size_t k = 1; k < centres.size(); ++k) {
    if (lanes->at(centres[k]) == RouteLanes::Where::OffRoute) oncoming[k] = (centres[k] - centres[k - 1]).norm();
  }
  const std::size_t window = static_cast<std::size_t>(c.direction_window_s / kSimulationStep + 1e-9);
  double most = 0.0;
  for (std::size_t k = 0; k < oncoming.size(); ++k) {
    double sum = 0.0;
    for (std::size_t j = k >= window ? k - window : 0; j <= k; ++j) sum += oncoming[j];
    most = std::max(most, sum);
  }
  return most < c.direction_ok_m ? 1.0 : most < c.direction_max_m ? 0.5 : 0.0;
}

double laneKeeping(const std::vector<StepState>& steps, const RouteLanes* lanes, const EpdmsConfig& c) {
  const int needed = static_cast<int>(std::ceil(c.lane_keeping_s / kSimulationStep - 1e-9));
  int run = 0;
  for (const auto& s : steps) {
    if (lanes && lanes->at(bodyCentre(s.ego)) == RouteLanes::Where::Intersection) continue;
    run = std::abs(s.lateral_offset_m) > c.lane_keeping_m ? run + 1 : 0;
    if (run >= needed) return 0.0;
  }
  return 1.0;
}

double historyComfort(const std::vector<StepState>& history, const std::vector<StepState>& rollout,
                      const ScoringConfig& scoring, double wheelbase) {
  if (history.size() < 2) return 1.0;  // at most the state the rollout starts from: no past
  std::vector<StepState> joined = history;
  joined.insert(joined.end(), rollout.begin(), rollout.end());
  return nuplanComfortable(joined, scoring, wheelbase) ? 1.0 : 0.0;
}

std::optional<double> extendedComfort(const std::vector<StepState>& previous, const std::vector<StepState>& current,
                                      double offset_s, const EpdmsConfig& c, double wheelbase) {
  const auto shift = static_cast<std::size_t>(std::lround(offset_s / kSimulationStep));
  if (previous.size() < shift + 2 || current.size() < 2) return std::nullopt;
  const std::size_t n = std::min(previous.size() - shift, current.size());
  const ComfortSeries a = nuplanComfortSeries(previous, wheelbase, 2), b = nuplanComfortSeries(current, wheelbase, 2);
  if (a.magnitude.empty() || b.magnitude.empty() || a.jerk.empty() || b.jerk.empty()) return std::nullopt;
  const bool ok = rms(a.magnitude, b.magnitude, shift, n) <= c.max_accel_rms && rms(a.jerk, b.jerk, shift, n) <= c.max_jerk_rms &&
                  rms(a.yaw_rate, b.yaw_rate, shift, n) <= c.max_yaw_rate_rms &&
                  rms(a.yaw_accel, b.yaw_accel, shift, n) <= c.max_yaw_accel_rms;
  return ok ? 1.0 : 0.0;
}

namespace {

double epdmAggregate(const EpdmScore& s, const PdmsConfig& c) {
  const EpdmsConfig& v = c.v2;
  double weights = c.weight_progress + c.weight_ttc + v.weight_lane_keeping + v.weight_history_comfort;
  double weighted = c.weight_progress * s.ep + c.weight_ttc * s.ttc + v.weight_lane_keeping * s.lk + v.weight_history_comfort * s.hc;
  if (s.ec) {
    weights += v.weight_extended_comfort;
    weighted += v.weight_extended_comfort * *s.ec;
  }
  if (!(weights > 0)) throw std::invalid_argument("pdms.v2: the weights of EPDMS's weighted terms sum to 0");
  return s.nc * s.dac * s.ddc.value_or(1.0) * weighted / weights;
}

}  // namespace

EpdmScore epdmTerms(const PdmScore& v1, std::optional<double> ddc, double lk, double hc, std::optional<double> ec) {
  EpdmScore s;
  s.nc = v1.nc;
  s.dac = v1.dac;
  s.ep = v1.ep;
  s.ttc = v1.ttc;
  s.ddc = ddc;
  s.lk = lk;
  s.hc = hc;
  s.ec = ec;
  return s;
}

EpdmScore epdmScore(EpdmScore agent, const EpdmScore* human, const PdmsConfig& c) {
  agent.score_unfiltered = epdmAggregate(agent, c);
  if (human && c.v2.human_filter) {
    const auto drop = [](double& term, double by_human) {
      if (by_human == 0.0) term = 1.0;
    };
    drop(agent.nc, human->nc);
    drop(agent.dac, human->dac);
    drop(agent.ttc, human->ttc);
    drop(agent.lk, human->lk);
    if (agent.ddc && human->ddc && *human->ddc == 0.0) agent.ddc = 1.0;
  }
  agent.score = epdmAggregate(agent, c);
  return agent;
}

}  // namespace occloop
