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

namespace occloop {
namespace {

SE3 worldFromEgo(const BicycleState& s) { return SE3(quaternionFromYaw(s.yaw), Eigen::Vector3d(s.x, s.y, 0.0)); }

double routeSpeedLimit(const BuiltScenario& s) {
  double limit = INFINITY;
  for (const auto& id : s.config.ego.route) {
    double edge = 0;
    for (const auto& l : s.net.edge(id)->lanes) edge = std::max(edge, l.speed);
    limit = std::min(limit, edge);
  }
  return limit;
}

// The route ahead as the planner sees it: the ST-P3 command of the point max(3 s x speed, 10 m)
// ahead, and the centre line from 5 m behind to 60 m ahead, in the ego frame.
Route routeAhead(const BuiltScenario& s, const BicycleState& ego, double progress_m) {
  const SE3 ego_from_world = worldFromEgo(ego).inverse();
  const auto inEgo = [&](const Eigen::Vector2d& p) { return (ego_from_world * Eigen::Vector3d(p.x(), p.y(), 0)).head<2>().eval(); };
  const double start = s.config.ego.position;
  Route r;
  const double ahead = std::max(3.0 * ego.speed, 10.0);
  r.command = commandFromFinalOffset(inEgo(pointAtArcLength(s.route_centreline, start + progress_m + ahead).xy).y());
  for (double d = -5.0; d <= 60.0; d += 2.0) r.centreline.push_back(inEgo(pointAtArcLength(s.route_centreline, start + progress_m + d).xy));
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
  Episode(const BuiltScenario& s, const PlanningStack& stack, const ClosedLoopParams& params, const ScoringConfig& scoring,
          const ExpertRun& expert, const std::vector<StepObserver*>& extra_observers)
      : scenario_(s), stack_(stack), params_(params), expert_(expert),
        controller_(makeController(params.controller, params.controller_params)),
        traffic_(makeTrafficBackend(trafficBackendFor(s.config, params.traffic), {&s, &expert})),
        observations_(s.world, s.map, worldObservationParams(stack, params), result_.stage_ms),
        metrics_(s, scoring, result_), series_(metrics_, result_, params.series_actor_range_m, result_.series),
        scoring_(scoring) {
    observers_ = {&metrics_, &series_};
    observers_.insert(observers_.end(), extra_observers.begin(), extra_observers.end());
    for (const auto& c : s.crossing_triggers) crossing_started_.push_back(std::isfinite(s.world.walkers[c.walker].start_time));
    ego_ = traffic_->start();
    signals_ = traffic_->signalsAhead();
    updateFrontArc();
    remember(0);
    speed_limit_ = routeSpeedLimit(s);
    result_.end_reason = "time_out";
  }

  EpisodeResult run() {
    const int every = std::max(1, static_cast<int>(std::lround(1.0 / (params_.replan_rate_hz * kSimulationStep))));
    const int steps = static_cast<int>(std::lround(scenario_.config.duration / kSimulationStep));
    for (int k = 0; k < steps; ++k) {
      const double t = k * kSimulationStep;
      if (k % every == 0) replan(t);
      advance(k);
      const bool done = timedStage(result_.stage_ms, "metrics", [&] { return measure(t + kSimulationStep); });
      remember(k + 1);
      if (done) break;
    }
    result_.metrics = episodeMetrics(result_, expert_.progress_m, scenario_.route_length, scoring_, egoVehicle().wheelbase);
    for (StepObserver* o : observers_) o->onEnd(result_);
    return std::move(result_);
  }

 private:
  // Crossings that wait for the ego step out once its front is near enough (each once).
  std::vector<std::string> triggerCrossings(double t) {
    std::vector<std::string> stepped_out;
    for (std::size_t i = 0; i < scenario_.crossing_triggers.size(); ++i) {
      const auto& c = scenario_.crossing_triggers[i];
      if (crossing_started_[i] || c.route_arc - front_arc_ > c.distance) continue;
      traffic_->startWalker(c.walker, t);
      crossing_started_[i] = true;
      stepped_out.push_back(scenario_.world.walkers[c.walker].id);
    }
    return stepped_out;
  }

  // The arc length of the ego's front along the route (red lights, walls), once per step.
  void updateFrontArc() {
    const Eigen::Vector2d front = bodyCentre(ego_) + 0.5 * egoVehicle().length * Eigen::Vector2d(std::cos(ego_.yaw), std::sin(ego_.yaw));
    front_arc_ = projectOntoPolyline(scenario_.route_centreline, front).s;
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
    sensed_.push_back({k * kSimulationStep, ego_, traffic_->shapes(), signals_, progress_, front_arc_});
    while (static_cast<int>(sensed_.size()) > params_.latency_steps + 1) sensed_.pop_front();
  }

  // What the ego saw `latency_steps` ago (or at the start, early on), as the observation's ego.
  EgoObservation sensedEgo(const Sensed& seen) const {
    const ScenarioConfig& c = scenario_.config;
    // The scene of a sample token is the scenario and its seed: a noisy row's draws are seeded by
    // scenario, seed and step (the token's timestamp).
    EgoObservation eo{fmt::format("{}#{}", c.name, c.seed), std::llround(seen.t * 1e6), worldFromEgo(seen.ego), {},
                      routeAhead(scenario_, seen.ego, seen.progress), {}};
    eo.state = {seen.ego.speed, seen.ego.acceleration, seen.ego.yawRate(egoVehicle().wheelbase), seen.ego.steering};
    eo.route.previous_plan = previousPlan(reference_, seen.ego, seen.t);
    eo.stop_walls = stopWalls(seen.signals, scenario_.route_centreline, seen.front_arc, seen.ego.speed, params_.stop_for_yellow_decel);
    return eo;
  }

  void replan(double t) {
    const Sensed& seen = sensed_.front();
    const EgoObservation eo = sensedEgo(seen);
    Observation obs = observations_.observe(eo, seen.shapes);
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
    timedStage(result_.stage_ms, "traffic", [&] { traffic_->beginStep(k); });
    previous_ego_ = ego_;
    ego_ = timedStage(result_.stage_ms, "control", [&] { return controller_->step(ego_, reference_, t, kSimulationStep); });
    timedStage(result_.stage_ms, "traffic", [&] {
      traffic_->finishStep(k, ego_);
      signals_ = traffic_->signalsAhead();
    });
  }

  // The step to the observers; true when the episode ends.
  bool measure(double t) {
    const PolylinePoint on_route = projectOntoPolyline(scenario_.route_centreline, bodyCentre(ego_));
    progress_ = std::max(progress_, on_route.s - scenario_.config.ego.position);
    const StepState state{t, ego_, progress_, on_route.lateral, speed_limit_};
    updateFrontArc();
    const std::vector<std::string> stepped_out = triggerCrossings(t);
    const StepEvent event{t, ego_, previous_ego_, state, traffic_->shapes(), signals_, front_arc_, *traffic_, stepped_out};
    for (StepObserver* o : observers_) o->onStep(event);
    return ended();
  }

  bool ended() {
    if (progress_ >= scenario_.route_length - 1.0) {
      result_.end_reason = "route_completed";
      return true;
    }
    if (!metrics_.atFault() || !params_.end_on_collision) return false;
    result_.end_reason = "collision";
    return true;
  }

  const BuiltScenario& scenario_;
  const PlanningStack& stack_;
  const ClosedLoopParams& params_;
  const ExpertRun& expert_;
  EpisodeResult result_;
  std::unique_ptr<Controller> controller_;
  std::unique_ptr<TrafficBackend> traffic_;
  WorldObservations observations_;
  MetricsObserver metrics_;
  SeriesObserver series_;
  const ScoringConfig& scoring_;
  std::vector<StepObserver*> observers_;     // metrics, series, then the caller's
  BicycleState ego_, previous_ego_;
  std::vector<TrafficSim::SignalAhead> signals_;  // ahead of the ego after the last step
  std::deque<Sensed> sensed_;
  std::vector<bool> crossing_started_;  // per crossing trigger
  double speed_limit_ = 0.0, progress_ = 0.0, front_arc_ = 0.0;
  Trajectory reference_;  // the plan being tracked (world frame, timed)
};

}  // namespace

EpisodeResult runEpisode(const BuiltScenario& s, const PlanningStack& stack, const ClosedLoopParams& params,
                         const ScoringConfig& scoring, const ExpertRun& expert, const std::vector<StepObserver*>& observers) {
  if (!stack.available()) throw std::invalid_argument("closed loop: the row cannot run here: " + stack.missing());
  return Episode(s, stack, params, scoring, expert, observers).run();
}

}  // namespace occloop
