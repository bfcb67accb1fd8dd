#pragma once
// One closed-loop episode in nuPlan's shape: every 0.1 s step, at the replanning rate, the ego
// observes (an ObservationProvider: the simulated world, sim/world/observe, the same observation
// the synthetic logs are made of) what it sensed `latency_steps` ago, the row's planning stack
// plans, and between replans the controller tracks the plan on the kinematic bicycle; a traffic
// backend (traffic_backend.hpp: SUMO reacting to the ego, or the expert's traffic replayed) moves
// the other road users; red lights ahead reach the planner as virtual walls. Step observers
// (episode_observers.hpp) take the metrics, the time series and the files; the episode ends when
// the route is completed, at the scenario's duration, or (optionally) at the first at-fault
// collision.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "planning/control/controller.hpp"
#include "sim/closedloop/closed_loop_metrics.hpp"
#include "sim/closedloop/episode_observers.hpp"
#include "sim/closedloop/episode_setting.hpp"
#include "sim/closedloop/observation_provider.hpp"
#include "sim/closedloop/scenario.hpp"
#include "sim/closedloop/sumo_traffic.hpp"
#include "sim/closedloop/traffic_backend.hpp"
#include "sim/pipeline/planning_stack.hpp"
#include "sim/sensors/visibility_filter.hpp"

namespace occloop {

struct ClosedLoopParams {
  double replan_rate_hz = 10.0;  // 10 (every step) or a divisor of it, e.g. 2
  std::string controller = "lqr_pid";
  ControllerParams controller_params;
  bool end_on_collision = true;  // the first at-fault collision ends the episode
  double box_range_m = 60.0;     // observation: boxes farther from the ego are left out
  double occupancy_range_m = 0.0;  // observation: > 0: occupancy columns farther from the ego are free
  std::string annotation = "body";  // what a GT box covers: body (a detector's box) | full_extent
  double stop_for_yellow_decel = 3.0;  // m/s^2: a yellow light the ego can stop for at this is a wall
  double series_actor_range_m = 60.0;  // actors within this of the ego go into the time series
  int latency_steps = 0;  // a replan sees the world (and the ego) as it was this many 0.1 s steps ago
  VisibilityParams visibility;  // observation: what the rig could not see removed (off by default)
  // The rig a camera source's images are rendered from (only when a row's source reads cameras).
  std::string camera_rig = "configs/sensors/nuscenes_rig.yaml";
  // The traffic backend (traffic_backend.hpp), or "scenario": the scenario's mode decides
  // (reactive: sumo_reactive, non_reactive: sumo_replay).
  std::string traffic = "scenario";
  template <class A>
  void visit(A& a) {
    a("replan_rate_hz", replan_rate_hz, Domain::openClosed(0, 10));
    a.named("controller", controller, "controller", controllerNames());
    a("controller_params", controller_params);
    a("end_on_collision", end_on_collision);
    a("box_range_m", box_range_m, Domain::openClosed(0, 1000));
    a("occupancy_range_m", occupancy_range_m, Domain::closed(0, 1000));
    a.oneOf("annotation", annotation, {"body", "full_extent"});
    a("stop_for_yellow_decel", stop_for_yellow_decel, Domain::nonNegative());
    a("series_actor_range_m", series_actor_range_m, Domain::nonNegative());
    a("latency_steps", latency_steps, Domain::closed(0, 100));
    a("visibility", visibility);
    a("camera_rig", camera_rig);
    std::vector<std::string> backends = trafficBackendNames();
    backends.insert(backends.begin(), "scenario");
    a.named("traffic", traffic, "traffic backend", backends);
  }
};

struct EpisodeResult : EpisodeTrace {
  std::string end_reason;  // route_completed | time_out | collision
  EpisodeMetrics metrics;
  std::vector<nlohmann::json> series;       // per step: ego state, plan, cost, metrics
  std::map<std::string, double> stage_ms;   // wall time per stage, summed (traffic, observe, plan, control, metrics)
};

// The simulation steps between replans at params.replan_rate_hz. Throws std::invalid_argument
// naming the keys for a rate that is not 10 Hz / n (the loop steps at 0.1 s) and for a replan
// interval longer than `horizon` (the controller would run past the end of a plan).
int replanEverySteps(const ClosedLoopParams& params, const Horizon& horizon);

// Runs one episode of `stack` in `setting`: `traffic` moves the other road users, `observations`
// builds what the row's source reads, `expert_progress_m` is the reference of the progress ratio;
// `observers` see every replan and step after the loop's own (metrics, series) and the result at
// the end. Throws std::invalid_argument when the stack cannot run here.
EpisodeResult runEpisode(const EpisodeSetting& setting, TrafficBackend& traffic, ObservationProvider& observations,
                         const PlanningStack& stack, const ClosedLoopParams& params, const ScoringConfig& scoring,
                         double expert_progress_m, const std::vector<StepObserver*>& observers = {});

// Runs one episode of `stack` in `scenario` (its setting, SUMO traffic and world observations); `observers` see every replan and step after the
// loop's own (metrics, series) and the result at the end. Throws std::runtime_error when SUMO
// cannot start the scenario or the ego cannot be inserted, std::invalid_argument when a
// non_reactive scenario comes without the expert's traffic or params.traffic names a backend the
// scenario cannot run on.
EpisodeResult runEpisode(const BuiltScenario& scenario, const PlanningStack& stack, const ClosedLoopParams& params,
                         const ScoringConfig& scoring, const ExpertRun& expert,
                         const std::vector<StepObserver*>& observers = {});

}  // namespace occloop
