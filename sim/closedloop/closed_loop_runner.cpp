#include "sim/closedloop/closed_loop_runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>

#include "core/geometry/polyline.hpp"
#include "core/vehicle/vehicle_params.hpp"
#include "sim/closedloop/observation_provider.hpp"
#include "sim/closedloop/stage_clock.hpp"
#include "sim/closedloop/traffic_signals.hpp"
#include "sim/openloop/logged_route.hpp"

namespace occloop {
namespace {

SE3 worldFromEgo(const BicycleState& s) { return SE3(quaternionFromYaw(s.yaw), Eigen::Vector3d(s.x, s.y, 0.0)); }

// The route ahead as the planner sees it: the ST-P3 command of the point max(3 s x speed, 10 m)
// ahead, and routeWindow's centre line.
Route routeAhead(const EpisodeSetting& s, const BicycleState& ego, double progress_m) {
  const SE3 ego_from_world = worldFromEgo(ego).inverse();
  const auto inEgo = [&](const Eigen::Vector2d& p) { return (ego_from_world * Eigen::Vector3d(p.x(), p.y(), 0)).head<2>().eval(); };
  const double start = s.route_start_m;
  Route r;
  const double ahead = std::max(3.0 * ego.speed, 10.0);
  r.command = commandFromFinalOffset(inEgo(pointAtArcLength(s.route_centreline, start + progress_m + ahead).xy).y());
  r.centreline = routeWindow(s.route_centreline, start + progress_m, ego_from_world);
  return r;
}

// The reference being tracked (world frame, timed) as Route::previous_plan at pose `ego` and time
// t: its points after t, in that pose's frame, with their times from t.
std::vector<Eigen::Vector3d> previousPlan(const Trajectory& reference, const BicycleState& ego, double t) {
  const SE3 ego_from_world = worldFromEgo(ego).inverse();
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : reference.points) {
    if (p.t <= t + 1e-9) continue;
    const Eigen::Vector3d e = ego_from_world * Eigen::Vector3d(p.x, p.y, 0.0);
    out.emplace_back(p.t - t, e.x(), e.y());
  }
  return out;
}

// The plan (ego frame at planning time) as a timed reference in the world, from the ego's pose now.
Trajectory worldReference(const Trajectory& plan, const BicycleState& ego, double t) {
  const SE3 world_from_ego = worldFromEgo(ego);
  Trajectory ref;
  ref.points.push_back({t, ego.x, ego.y, ego.yaw, ego.speed});
  for (const auto& p : plan.points) {
    const Eigen::Vector3d w = world_from_ego * Eigen::Vector3d(p.x, p.y, 0.0);
    ref.points.push_back({t + p.t, w.x(), w.y(), std::remainder(ego.yaw + p.yaw, 2 * M_PI), p.v});
  }
  return ref;
}

// What a world observation of the row includes: its source's occupancy and cameras, the
// experiment's ranges and visibility filter.
WorldObservationParams worldObservationParams(const PlanningStack& stack, const ClosedLoopParams& params) {
  WorldObservationParams w;
  w.observe.annotation = annotationPolicyFromString(params.annotation);
  w.observe.box_range_m = params.box_range_m;
  w.observe.occupancy_range_m = params.occupancy_range_m;
  w.observe.occupancy = stack.readsOccupancy();  // voxelizing the world is the observation's largest cost
  if (params.visibility.any()) w.visibility = params.visibility;
  w.cameras = stack.readsCameras();
  w.camera_rig = params.camera_rig;
  return w;
}

// The state of one episode while it runs; each step is replan (at the rate), advance, measure.
class Episode {
 public:
  Episode(const EpisodeSetting& s, TrafficBackend& traffic, ObservationProvider& observations, const PlanningStack& stack,
          const ClosedLoopParams& params, const ScoringConfig& scoring, double expert_progress_m,
          const std::vector<StepObserver*>& extra_observers)
      : setting_(s), traffic_(traffic), observations_(observations), stack_(stack), params_(params), scoring_(scoring),
        expert_progress_m_(expert_progress_m), controller_(makeController(params.controller, params.controller_params)),
        metrics_(s, scoring, result_), series_(metrics_, result_, params.series_actor_range_m, result_.series) {
    observers_ = {&metrics_, &series_};
    observers_.insert(observers_.end(), extra_observers.begin(), extra_observers.end());
    for (const auto& c : s.crossing_triggers) crossing_started_.push_back(std::isfinite(s.world->walkers[c.walker].start_time));
    ego_ = traffic_.start();
    signals_ = traffic_.signalsAhead();
    updateFrontArc();
    remember(0);
    result_.end_reason = "time_out";
  }

  EpisodeResult run() {
    const int every = replanEverySteps(params_, stack_.horizon());
    const int steps = static_cast<int>(std::lround(setting_.duration_s / kSimulationStep));
    for (int k = 0; k < steps; ++k) {
      const double t = k * kSimulationStep;
      if (k % every == 0) replan(t);
      advance(k);
      const bool done = timedStage(result_.stage_ms, "metrics", [&] { return measure(t + kSimulationStep); });
      remember(k + 1);
      if (done) break;
    }
    result_.metrics = episodeMetrics(result_, expert_progress_m_, setting_.route_length_m, scoring_, egoVehicle().wheelbase);
    for (StepObserver* o : observers_) o->onEnd(result_);
    return std::move(result_);
  }

 private:
  // Crossings that wait for the ego step out once its front is near enough (each once).
  std::vector<std::string> triggerCrossings(double t) {
    std::vector<std::string> stepped_out;
    for (std::size_t i = 0; i < setting_.crossing_triggers.size(); ++i) {
      const auto& c = setting_.crossing_triggers[i];
      if (crossing_started_[i] || c.route_arc - front_arc_ > c.distance) continue;
      traffic_.startWalker(c.walker, t);
      crossing_started_[i] = true;
      stepped_out.push_back(setting_.world->walkers[c.walker].id);
    }
    return stepped_out;
  }

  // The arc length of the ego's front along the route (red lights, walls), once per step.
  void updateFrontArc() {
    const Eigen::Vector2d front = bodyCentre(ego_) + 0.5 * egoVehicle().length * Eigen::Vector2d(std::cos(ego_.yaw), std::sin(ego_.yaw));
    front_arc_ = projectOntoPolyline(setting_.route_centreline, front).s;
  }

  // What the ego senses at a step, kept for `latency_steps` steps: a replan sees the oldest.
  struct Sensed {
    double t = 0.0;
    BicycleState ego;
    std::vector<ActorShape> shapes;
    std::vector<TrafficSim::SignalAhead> signals;
    double progress = 0.0, front_arc = 0.0;
  };

  void remember(int k) {  // after k steps
    sensed_.push_back({k * kSimulationStep, ego_, traffic_.shapes(), signals_, progress_, front_arc_});
    while (static_cast<int>(sensed_.size()) > params_.latency_steps + 1) sensed_.pop_front();
  }

  // What the ego saw `latency_steps` ago (or at the start, early on), as the observation's ego.
  EgoObservation sensedEgo(const Sensed& seen) const {
    // The scene of a sample token is the setting and its seed: a noisy row's draws are seeded by
    // scenario, seed and step (the token's timestamp).
    EgoObservation eo{fmt::format("{}#{}", setting_.name, setting_.seed), std::llround(seen.t * 1e6), worldFromEgo(seen.ego), {},
                      routeAhead(setting_, seen.ego, seen.progress), {}};
    eo.state = {seen.ego.speed, seen.ego.acceleration, seen.ego.yawRate(egoVehicle().wheelbase), seen.ego.steering};
    eo.route.previous_plan = previousPlan(reference_, seen.ego, seen.t);
    eo.stop_walls = stopWalls(seen.signals, setting_.route_centreline, seen.front_arc, seen.ego.speed, params_.stop_for_yellow_decel);
    return eo;
  }

  void replan(double t) {
    const Sensed& seen = sensed_.front();
    const EgoObservation eo = sensedEgo(seen);
    Observation obs = observations_.observe(eo, seen.shapes, result_.stage_ms);
    PlanningStack::Step step = timedStage(result_.stage_ms, "plan", [&] { return stack_.run(std::move(obs)); });
    if (step.estimate.occupancy) observations_.recycle(std::move(*step.estimate.occupancy));
    // The plan starts from the pose it was made for; the controller tracks it from where it is now.
    reference_ = worldReference(step.plan.trajectory, seen.ego, seen.t);
    const ReplanEvent event{t, seen.t, eo, step, reference_, observations_.unseen()};
    for (StepObserver* o : observers_) o->onReplan(event);
  }

  // The controller moves the ego for step k; the traffic backend moves the others.
  void advance(int k) {
    const double t = k * kSimulationStep;
    timedStage(result_.stage_ms, "traffic", [&] { traffic_.beginStep(k); });
    previous_ego_ = ego_;
    ego_ = timedStage(result_.stage_ms, "control", [&] { return controller_->step(ego_, reference_, t, kSimulationStep); });
    timedStage(result_.stage_ms, "traffic", [&] {
      traffic_.finishStep(k, ego_);
      signals_ = traffic_.signalsAhead();
    });
  }

  // The step to the observers; true when the episode ends.
  bool measure(double t) {
    const PolylinePoint on_route = projectOntoPolyline(setting_.route_centreline, bodyCentre(ego_));
    progress_ = std::max(progress_, on_route.s - setting_.route_start_m);
    const StepState state{t, ego_, progress_, on_route.lateral, setting_.speed_limit_mps};
    updateFrontArc();
    const std::vector<std::string> stepped_out = triggerCrossings(t);
    const StepEvent event{t, ego_, previous_ego_, state, traffic_.shapes(), signals_, front_arc_, traffic_, stepped_out};
    for (StepObserver* o : observers_) o->onStep(event);
    return ended();
  }

  bool ended() {
    if (progress_ >= setting_.route_length_m - 1.0) {
      result_.end_reason = "route_completed";
      return true;
    }
    if (!metrics_.atFault() || !params_.end_on_collision) return false;
    result_.end_reason = "collision";
    return true;
  }

  const EpisodeSetting& setting_;
  TrafficBackend& traffic_;
  ObservationProvider& observations_;
  const PlanningStack& stack_;
  const ClosedLoopParams& params_;
  const ScoringConfig& scoring_;
  double expert_progress_m_;
  EpisodeResult result_;
  std::unique_ptr<Controller> controller_;
  MetricsObserver metrics_;
  SeriesObserver series_;
  std::vector<StepObserver*> observers_;     // metrics, series, then the caller's
  BicycleState ego_, previous_ego_;
  std::vector<TrafficSim::SignalAhead> signals_;  // ahead of the ego after the last step
  std::deque<Sensed> sensed_;
  std::vector<bool> crossing_started_;  // per crossing trigger
  double progress_ = 0.0, front_arc_ = 0.0;
  Trajectory reference_;  // the plan being tracked (world frame, timed)
};

}  // namespace

int replanEverySteps(const ClosedLoopParams& params, const Horizon& horizon) {
  const double steps = 1.0 / (params.replan_rate_hz * kSimulationStep);
  const int every = static_cast<int>(std::lround(steps));
  if (every < 1 || std::abs(steps - every) > 1e-6) {
    throw std::invalid_argument(fmt::format("params.replan_rate_hz {:g}: the loop steps every {:g} s, so the rate must be "
                                            "{:g} Hz / n (10, 5, 2, 1, ...)", params.replan_rate_hz, kSimulationStep,
                                            1.0 / kSimulationStep));
  }
  if (every * kSimulationStep > horizon.seconds() + 1e-9) {
    throw std::invalid_argument(fmt::format("params.replan_rate_hz {:g} replans every {:g} s, past the end of a plan "
                                            "(horizon: {} = {:g} s)", params.replan_rate_hz, every * kSimulationStep,
                                            horizon.text(), horizon.seconds()));
  }
  return every;
}

EpisodeResult runEpisode(const EpisodeSetting& setting, TrafficBackend& traffic, ObservationProvider& observations,
                         const PlanningStack& stack, const ClosedLoopParams& params, const ScoringConfig& scoring,
                         double expert_progress_m, const std::vector<StepObserver*>& observers) {
  if (!stack.available()) throw std::invalid_argument("closed loop: the row cannot run here: " + stack.missing());
  return Episode(setting, traffic, observations, stack, params, scoring, expert_progress_m, observers).run();
}

EpisodeResult runEpisode(const BuiltScenario& s, const PlanningStack& stack, const ClosedLoopParams& params,
                         const ScoringConfig& scoring, const ExpertRun& expert, const std::vector<StepObserver*>& observers) {
  if (!stack.available()) throw std::invalid_argument("closed loop: the row cannot run here: " + stack.missing());
  const EpisodeSetting setting = scenarioSetting(s);
  TrafficContext context;
  context.scenario = &s;
  context.expert = &expert;
  const auto traffic = makeTrafficBackend(trafficBackendFor(s.config, params.traffic), context);
  WorldObservations observations(s.world, s.map, worldObservationParams(stack, params));
  return runEpisode(setting, *traffic, observations, stack, params, scoring, expert.progress_m, observers);
}

}  // namespace occloop
