#pragma once
// Step observers of a closed-loop episode (nuPlan's simulation callbacks): the loop tells each
// what a replan produced and where a step left the ego and the traffic; a new metric, file or
// picture is a new observer, not an edit of the loop. The loop's own:
//   MetricsObserver  the per-step metrics (collisions, time to collision, drivable area, driving
//                    direction, red lights, the nearest actor) into the episode's trace
//   SeriesObserver   the time series: a JSON line per step (ego state, plan, costs, metrics, actors)
// and, for a results folder, EpisodeFilesObserver (the series file, its plots, BEV strip and video).

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/closedloop/closed_loop_metrics.hpp"
#include "sim/closedloop/episode_setting.hpp"
#include "sim/closedloop/scenario.hpp"
#include "sim/closedloop/traffic_backend.hpp"
#include "sim/closedloop/traffic_signals.hpp"
#include "sim/pipeline/planning_stack.hpp"
#include "sim/sensors/visibility_filter.hpp"
#include "sim/world/observe.hpp"

namespace occloop {

struct ReplanEvent {
  double t = 0.0;           // the loop's time at the replan
  double observed_t = 0.0;  // the time of what the replan saw (earlier with latency)
  const EgoObservation& ego;           // the pose, state, route, command and stop walls it saw
  const PlanningStack::Step& step;     // estimate, planner input and plan
  const Trajectory& reference;         // the plan as the controller's timed world-frame reference
  std::optional<VisibilityStats> unseen;  // what the observation left out as unseen
};

struct StepEvent {
  double t = 0.0;  // after the step
  const BicycleState& ego;
  const BicycleState& previous;         // before it
  const StepState& state;               // progress and lateral offset along the route, speed limit
  const std::vector<ActorShape>& shapes;  // the traffic after the step
  const std::vector<TrafficSim::SignalAhead>& signals;
  double front_arc_m = 0.0;             // the ego's front along the route centreline
  const TrafficBackend& traffic;
  const std::vector<std::string>& stepped_out;  // walkers whose crossing the ego triggered
};

struct EpisodeResult;

class StepObserver {
 public:
  virtual ~StepObserver() = default;
  virtual void onReplan(const ReplanEvent&) {}
  virtual void onStep(const StepEvent&) {}
  virtual void onEnd(const EpisodeResult&) {}
};

// The metrics of every step into `trace`, against the setting's exact world (its static objects
// and ground) or, without one, its map's drivable area, and its net's lanes (without a net, a log's
// route lanes: the metres driven off the lanes its ego drove, outside intersections; with
// neither the driving direction is not measured: 0 m against traffic).
class MetricsObserver : public StepObserver {
 public:
  MetricsObserver(const EpisodeSetting& setting, const ScoringConfig& scoring, EpisodeTrace& trace);
  void onStep(const StepEvent& e) override;
  // This step's new collisions and whether it passed a stop line at red.
  const std::vector<Collision>& fresh() const { return fresh_; }
  bool atFault() const;
  bool redLight() const { return red_; }

 private:
  bool drivable(const BicycleState& ego) const;
  double wrongWay(const Eigen::Vector2d& centre, const Eigen::Vector2d& moved) const;

  const EpisodeSetting& setting_;
  const ScoringConfig& scoring_;
  EpisodeTrace& trace_;
  const World no_world_;  // what a setting without a world collides with: nothing static
  std::optional<MapRegion> map_drivable_;
  std::map<std::string, bool> hit_;
  RedLightMonitor red_lights_;
  std::vector<Collision> fresh_;
  bool red_ = false;
};

// A line per step into `series`: the replan's plan, costs and command where the step replanned,
// then the ego's state, the metrics (read from `metrics`, which observes first) and the actors
// within `actor_range_m`.
class SeriesObserver : public StepObserver {
 public:
  SeriesObserver(const MetricsObserver& metrics, const EpisodeTrace& trace, double actor_range_m,
                 std::vector<nlohmann::json>& series)
      : metrics_(metrics), trace_(trace), actor_range_m_(actor_range_m), series_(series) {}
  void onReplan(const ReplanEvent& e) override;
  void onStep(const StepEvent& e) override;

 private:
  const MetricsObserver& metrics_;
  const EpisodeTrace& trace_;
  double actor_range_m_;
  std::vector<nlohmann::json>& series_;
  nlohmann::json line_ = nlohmann::json::object();
};

// At the episode's end: its series as <row>.jsonl at `series_file` (atomically) and the pictures
// beside it (episode_plots.hpp), titled `title`.
class EpisodeFilesObserver : public StepObserver {
 public:
  EpisodeFilesObserver(std::filesystem::path series_file, std::string title)
      : file_(std::move(series_file)), title_(std::move(title)) {}
  void onEnd(const EpisodeResult& result) override;

 private:
  std::filesystem::path file_;
  std::string title_;
};

}  // namespace occloop
