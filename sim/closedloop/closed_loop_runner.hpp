#pragma once
// One closed-loop episode: SUMO steps at 0.1 s; at the replanning rate the ego observes the world
// (sim/world/observe: the same observation the synthetic logs are made of), the row's planning
// stack plans, and between replans the controller tracks the plan on the kinematic bicycle; the
// ego is placed in SUMO every step (moveToXY on its own route), so SUMO's drivers see it, follow it
// and brake for it (reactive); in non_reactive mode the ego meets the traffic of the expert's run
// instead, replayed by position. Red lights ahead reach the planner as virtual walls. Metrics are
// taken every step; the episode ends when the route is completed, at the scenario's duration, or
// (optionally) at the first at-fault collision.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "planning/control/controller.hpp"
#include "sim/closedloop/closed_loop_metrics.hpp"
#include "sim/closedloop/scenario.hpp"
#include "sim/pipeline/planning_stack.hpp"
#include "sim/sensors/observation_cameras.hpp"
#include "sim/sensors/visibility_filter.hpp"
#include "sim/world/observe.hpp"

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
  }
};

struct EpisodeResult : EpisodeTrace {
  std::string end_reason;  // route_completed | time_out | collision
  EpisodeMetrics metrics;
  std::vector<nlohmann::json> series;       // per step: ego state, plan, cost, metrics
  std::map<std::string, double> stage_ms;   // wall time per stage, summed (sumo, observe, plan, control, metrics)
};

// The expert: SUMO driving the ego's route itself from the same start for the scenario's
// duration. How far it gets is the reference for progress; its traffic is what a non_reactive
// episode replays.
struct ExpertRun {
  double progress_m = 0.0;
  // traffic[k]: every actor but the ego after k steps of 0.1 s from the ego's start (k = 0: at it);
  // recorded for non_reactive scenarios only (reactive ones never replay it)
  std::vector<std::vector<ActorState>> traffic;
};
ExpertRun recordExpert(const BuiltScenario& scenario);

// The expert's run as JSON and back, exactly (every double round-trips): a cache of it is read
// as if it had just been recorded.
nlohmann::json expertJson(const ExpertRun& run);
ExpertRun expertFromJson(const nlohmann::json& j);

// The expert of `scenario` for the episode `key` from `cache_file`, or recorded and written there
// (atomically) when the file is missing or holds another key. Concurrent callers of one file
// (the rows of a scenario in separate processes) take turns on a lock beside it, so the expert
// runs once. An empty path records without a cache.
ExpertRun cachedExpert(const BuiltScenario& scenario, const std::string& key, const std::filesystem::path& cache_file);

// Runs one episode of `stack` in `scenario`. Throws std::runtime_error when SUMO cannot start the
// scenario or the ego cannot be inserted, std::invalid_argument when a non_reactive scenario comes
// without the expert's traffic.
EpisodeResult runEpisode(const BuiltScenario& scenario, const PlanningStack& stack, const ClosedLoopParams& params,
                         const ScoringConfig& scoring, const ExpertRun& expert);

}  // namespace occloop
