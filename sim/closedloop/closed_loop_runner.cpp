#include "sim/closedloop/closed_loop_runner.hpp"

#include <fmt/format.h>

#include <chrono>
#include <deque>
#include <optional>
#include <algorithm>
#include <cmath>
#include <set>

#include "core/formats/file_io.hpp"
#include "core/formats/file_lock.hpp"
#include "core/formats/json_io.hpp"
#include "core/geometry/polyline.hpp"
#include "core/log/log.hpp"
#include "core/vehicle/vehicle_params.hpp"
#include "sim/closedloop/traffic_signals.hpp"

namespace occloop {
namespace {

constexpr double kStep = 0.1;  // SUMO's step (s)
constexpr const char* kEgo = "ego";

std::unique_ptr<TrafficSim> openSim(const BuiltScenario& s) {
  TrafficSimParams p;
  p.step_length = kStep;
  p.seed = s.config.seed;
  p.collision_action = "none";  // collisions are the metrics' to judge, not SUMO's to resolve
  return TrafficSim::open(s.files, p);
}

// The traffic alone for the scenario's warm-up (random trips fill the net; programmed lights run
// their programme at the episode's negative times), so that the episode starts in traffic.
void warmUp(TrafficSim& sim, const BuiltScenario& s) {
  const double warmup = s.config.warmupSeconds();
  const int steps = static_cast<int>(std::lround(warmup / kStep));
  for (int k = 0; k < steps; ++k) {
    applySignalProgrammes(sim, s, k * kStep - warmup);
    sim.step();
  }
}

void spawnActors(TrafficSim& sim, const BuiltScenario& s) {
  for (const auto& a : s.config.actors) {
    TrafficSim::VehicleSpawn v;
    v.id = a.id;
    v.type_id = a.type;
    v.route_edges = a.route.empty() ? std::vector<std::string>{a.edge} : a.route;
    v.depart = sim.time() + a.depart;
    v.position = a.position;
    v.speed = a.speed;
    v.lane = a.lane;
    sim.addVehicle(v);
  }
  for (const auto& st : s.stand_ins) {  // a construction zone's closed lane, for SUMO's drivers
    TrafficSim::VehicleSpawn v;
    v.id = st.type_id;
    v.type_id = st.type_id;
    v.route_edges = {st.edge};
    v.depart = sim.time();
    v.position = st.front;
    v.lane = st.lane;
    sim.addVehicle(v);
  }
}

// Actors whose stop time has come stand still from then on (each once), and so do the stand-ins;
// an actor that stops at a position gets its stop as soon as it is in the simulation.
void holdStopped(TrafficSim& sim, const BuiltScenario& s, double t, std::set<std::string>& held) {
  const auto hold = [&](const std::string& id) {
    if (held.count(id) || !sim.actor(id)) return;
    sim.holdSpeed(id, 0.0);
    held.insert(id);
  };
  for (const auto& a : s.config.actors) {
    const std::optional<double> stop = a.parked() ? 0.0 : a.stop_at;
    if (stop && *stop <= t + 1e-9) hold(a.id);
    if (a.stop_position && !held.count(a.id) && sim.actor(a.id)) {
      sim.stopAt(a.id, a.stopEdge(), *a.stop_position, a.lane_change ? a.lane_change->lane : a.lane);
      held.insert(a.id);
    }
  }
  for (const auto& st : s.stand_ins) hold(st.type_id);
}

// Actors whose scripted lane change has come change lanes (each once; one that has left the
// simulation is skipped).
void scriptLaneChanges(TrafficSim& sim, const ScenarioConfig& c, double t, std::set<std::string>& changed) {
  for (const auto& a : c.actors) {
    if (!a.lane_change || a.lane_change->at > t + 1e-9 || changed.count(a.id) || !sim.actor(a.id)) continue;
    sim.forceLaneChange(a.id, a.lane_change->lane, a.lane_change->duration);
    changed.insert(a.id);
  }
}

// Parked actors are held at their poses (placed again every step: SUMO would move them back).
void pinParked(TrafficSim& sim, const BuiltScenario& s) {
  for (const auto& p : s.parked) {
    if (sim.actor(p.id)) sim.moveVehicle(p.id, p.center, p.yaw, 0.0);
  }
}

// Inserts the ego at its start (SUMO's departPos is the front bumper's) and steps until it is in.
ActorState insertEgo(TrafficSim& sim, const ScenarioConfig& c, bool external) {
  TrafficSim::VehicleSpawn v;
  v.id = kEgo;
  v.type_id = kEgo;
  v.route_edges = c.ego.route;
  v.depart = sim.time();
  v.position = c.ego.position + 0.5 * egoVehicle().length;
  v.speed = c.ego.speed;
  v.lane = c.ego.lane;
  sim.addVehicle(v);
  for (int k = 0; k < 100 && !sim.actor(kEgo); ++k) sim.step();
  const auto ego = sim.actor(kEgo);
  if (!ego) throw std::runtime_error("scenario '" + c.name + "': the ego could not be inserted at its start within 10 s");
  if (external) sim.setExternal(kEgo);
  return *ego;
}

BicycleState bicycleOf(const ActorState& a) {
  BicycleState s;
  const Eigen::Vector2d dir(std::cos(a.yaw), std::sin(a.yaw));
  const Eigen::Vector2d rear = a.center.head<2>() - egoVehicle().center_ahead_of_rear_axle * dir;
  s.x = rear.x();
  s.y = rear.y();
  s.yaw = a.yaw;
  s.speed = a.speed;
  return s;
}

Eigen::Vector2d bodyCentre(const BicycleState& s) { return egoBox(s).center.head<2>(); }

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

class StageClock {
 public:
  explicit StageClock(std::map<std::string, double>& into) : into_(into) {}
  template <class F>
  auto time(const char* stage, F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    if constexpr (std::is_void_v<decltype(f())>) {
      f();
      into_[stage] += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    } else {
      auto r = f();
      into_[stage] += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      return r;
    }
  }

 private:
  std::map<std::string, double>& into_;
};

}  // namespace

ExpertRun recordExpert(const BuiltScenario& s) {
  auto sim = openSim(s);
  warmUp(*sim, s);
  spawnActors(*sim, s);
  applySignalProgrammes(*sim, s, 0.0);
  insertEgo(*sim, s.config, /*external=*/false);
  std::set<std::string> held, changed;
  const double start = s.config.ego.position;
  ExpertRun run;
  const bool record = s.config.mode == "non_reactive";
  const auto recordTraffic = [&] {
    if (!record) return;
    auto actors = sim->actors();
    actors.erase(std::remove_if(actors.begin(), actors.end(), [](const ActorState& a) { return a.id == kEgo; }),
                 actors.end());
    run.traffic.push_back(std::move(actors));
  };
  recordTraffic();
  bool arrived = false;
  const int steps = static_cast<int>(std::lround(s.config.duration / kStep));
  for (int k = 0; k < steps; ++k) {
    holdStopped(*sim, s, k * kStep, held);
    scriptLaneChanges(*sim, s.config, k * kStep, changed);
    pinParked(*sim, s);
    applySignalProgrammes(*sim, s, k * kStep);
    sim->step();
    recordTraffic();
    const auto ego = sim->actor(kEgo);
    arrived = arrived || !ego;  // it left the net at the route's end
    if (arrived) run.progress_m = s.route_length;
    if (!arrived) run.progress_m = std::max(run.progress_m, projectOntoPolyline(s.route_centreline, ego->center.head<2>()).s - start);
  }
  return run;
}

namespace {

nlohmann::json actorStateJson(const ActorState& a) {
  return {a.id, static_cast<int>(a.kind), a.type_id, a.vehicle_class, a.center.x(), a.center.y(), a.center.z(),
          a.yaw, a.speed, a.acceleration, a.length, a.width, a.height};
}

ActorState actorStateFromJson(const nlohmann::json& j) {
  ActorState a;
  a.id = j.at(0).get<std::string>();
  a.kind = static_cast<ActorKind>(j.at(1).get<int>());
  a.type_id = j.at(2).get<std::string>();
  a.vehicle_class = j.at(3).get<std::string>();
  a.center = Eigen::Vector3d(j.at(4).get<double>(), j.at(5).get<double>(), j.at(6).get<double>());
  a.yaw = j.at(7).get<double>();
  a.speed = j.at(8).get<double>();
  a.acceleration = j.at(9).get<double>();
  a.length = j.at(10).get<double>();
  a.width = j.at(11).get<double>();
  a.height = j.at(12).get<double>();
  return a;
}

}  // namespace

nlohmann::json expertJson(const ExpertRun& run) {
  nlohmann::json traffic = nlohmann::json::array();
  for (const auto& step : run.traffic) {
    nlohmann::json actors = nlohmann::json::array();
    for (const auto& a : step) actors.push_back(actorStateJson(a));
    traffic.push_back(std::move(actors));
  }
  return {{"progress_m", run.progress_m}, {"traffic", std::move(traffic)}};
}

ExpertRun expertFromJson(const nlohmann::json& j) {
  ExpertRun run;
  run.progress_m = j.at("progress_m").get<double>();
  for (const auto& step : j.at("traffic")) {
    std::vector<ActorState> actors;
    for (const auto& a : step) actors.push_back(actorStateFromJson(a));
    run.traffic.push_back(std::move(actors));
  }
  return run;
}

ExpertRun cachedExpert(const BuiltScenario& scenario, const std::string& key, const std::filesystem::path& cache_file) {
  if (cache_file.empty()) return recordExpert(scenario);
  std::filesystem::create_directories(cache_file.parent_path());
  const ExclusiveFileLock lock(cache_file.string() + ".lock");
  if (std::filesystem::is_regular_file(cache_file)) {
    try {
      const nlohmann::json j = readJsonFile(cache_file);
      if (j.value("key", std::string()) == key) {
        ExpertRun run = expertFromJson(j.at("run"));
        log().info("closedloop: {}: the expert's run read from {}", key, cache_file.string());
        return run;
      }
    } catch (const std::exception& e) {  // a damaged entry is recorded again, never trusted
      log().warn("closedloop: the expert cache {} is unreadable ({}); recording it again", cache_file.string(), e.what());
    }
  }
  ExpertRun run = recordExpert(scenario);
  writeFileAtomically(cache_file, nlohmann::json{{"key", key}, {"run", expertJson(run)}}.dump() + "\n");
  log().info("closedloop: {}: the expert's run recorded into {}", key, cache_file.string());
  return run;
}

namespace {

nlohmann::json actorsJson(const std::vector<ActorShape>& shapes, const BicycleState& ego, double range_m) {
  nlohmann::json out = nlohmann::json::array();
  const Eigen::Vector2d at(ego.x, ego.y);
  for (const auto& sh : shapes) {
    const Box3D& b = sh.annotation(AnnotationPolicy::FullExtent);
    if ((b.center.head<2>() - at).norm() > range_m) continue;
    const auto rect = [](const Box3D& r) { return nlohmann::json::array({r.center.x(), r.center.y(), r.yaw(), r.size.x(), r.size.y()}); };
    nlohmann::json a = {{"id", sh.id}, {"category", sh.category}, {"body", rect(sh.body)}};
    if (sh.irregular) {  // the parts outside the body too (loads, booms): what a picture must show
      for (const auto& part : sh.parts) a["parts"].push_back(rect(part.box));
    }
    out.push_back(std::move(a));
  }
  return out;
}

// The state of one episode while it runs; each step is replan (at the rate), advance, measure.
class Episode {
 public:
  Episode(const BuiltScenario& s, const PlanningStack& stack, const ClosedLoopParams& params, const ScoringConfig& scoring,
          const ExpertRun& expert)
      : s_(s), stack_(stack), params_(params), scoring_(scoring), expert_(expert), clock_(r_.stage_ms),
        controller_(makeController(params.controller, params.controller_params)), sim_(openSim(s)),
        walkers_(s.world.walkers) {
    replay_ = s.config.mode == "non_reactive";
    if (replay_ && expert.traffic.empty()) {
      throw std::invalid_argument("scenario '" + s.config.name + "': non_reactive needs the expert's recorded traffic");
    }
    op_.annotation = annotationPolicyFromString(params.annotation);
    op_.box_range_m = params.box_range_m;
    op_.occupancy_range_m = params.occupancy_range_m;
    op_.occupancy = stack.readsOccupancy();  // voxelizing the world is the observation's largest cost
    if (params.visibility.any()) {
      visibility_.emplace(s.world, SensorRig::load(params.visibility.sensor_rig), params.visibility);
    }
    if (const auto request = stack.readsCameras()) cameras_.emplace(s.world, SensorRig::load(params.camera_rig), *request);
    warmUp(*sim_, s);
    spawnActors(*sim_, s);
    applySignalProgrammes(*sim_, s, 0.0);
    ego_ = bicycleOf(insertEgo(*sim_, s.config, /*external=*/true));
    updateTraffic(0);
    signals_ = sim_->signalsAhead(kEgo);
    updateFrontArc();
    remember(0);
    speed_limit_ = routeSpeedLimit(s);
    r_.end_reason = "time_out";
  }

  EpisodeResult run() {
    const int every = std::max(1, static_cast<int>(std::lround(1.0 / (params_.replan_rate_hz * kStep))));
    const int steps = static_cast<int>(std::lround(s_.config.duration / kStep));
    for (int k = 0; k < steps; ++k) {
      const double t = k * kStep;
      nlohmann::json line = {{"t", t + kStep}};
      if (k % every == 0) replan(t, line);
      advance(k);
      const bool done = clock_.time("metrics", [&] { return measure(t + kStep, line); });
      remember(k + 1);
      r_.series.push_back(std::move(line));
      if (done) break;
    }
    r_.metrics = episodeMetrics(r_, expert_.progress_m, s_.route_length, scoring_, egoVehicle().wheelbase);
    return std::move(r_);
  }

 private:
  // The actors the ego meets after k steps: SUMO's (reactive) or the expert run's (non_reactive).
  void updateTraffic(int k) {
    if (!replay_) {
      shapes_ = sceneShapes(walkers_, sim_->actors(), walkerClock(), kEgo);
      return;
    }
    const auto& rec = expert_.traffic[std::min<std::size_t>(static_cast<std::size_t>(k), expert_.traffic.size() - 1)];
    shapes_ = sceneShapes(walkers_, rec, k * kStep, kEgo);
  }

  // The reactive walkers' clock: SUMO's, less the warm-up (the ego's insertion counts).
  double walkerClock() const { return sim_->time() - s_.config.warmupSeconds(); }

  // Crossings that wait for the ego step out once its front is near enough (each once).
  void triggerCrossings(double t, nlohmann::json& line) {
    for (const auto& c : s_.crossing_triggers) {
      Walker& w = walkers_[c.walker];
      if (std::isfinite(w.start_time) || c.route_arc - front_arc_ > c.distance) continue;
      w.start_time = replay_ ? t : walkerClock();  // the clock updateTraffic moves the walkers by
      line["steps_out"].push_back(w.id);
    }
  }

  // The arc length of the ego's front along the route (red lights, walls), once per step.
  void updateFrontArc() {
    const Eigen::Vector2d front = bodyCentre(ego_) + 0.5 * egoVehicle().length * Eigen::Vector2d(std::cos(ego_.yaw), std::sin(ego_.yaw));
    front_arc_ = projectOntoPolyline(s_.route_centreline, front).s;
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
    sensed_.push_back({k * kStep, ego_, shapes_, signals_, progress_, front_arc_});
    while (static_cast<int>(sensed_.size()) > params_.latency_steps + 1) sensed_.pop_front();
  }

  void replan(double t, nlohmann::json& line) {
    const Sensed& seen = sensed_.front();  // t - latency (or the start, early on)
    // The scene of a sample token is the scenario and its seed: a noisy row's draws are seeded by
    // scenario, seed and step (the token's timestamp).
    EgoObservation eo{fmt::format("{}#{}", s_.config.name, s_.config.seed), std::llround(seen.t * 1e6), worldFromEgo(seen.ego), {},
                      routeAhead(s_, seen.ego, seen.progress), {}};
    eo.state = {seen.ego.speed, seen.ego.acceleration, seen.ego.yawRate(egoVehicle().wheelbase), seen.ego.steering};
    eo.route.previous_plan = previousPlan(reference_, seen.ego, seen.t);
    eo.stop_walls = stopWalls(seen.signals, s_.route_centreline, seen.front_arc, seen.ego.speed, params_.stop_for_yellow_decel);
    Observation obs = clock_.time("observe", [&] { return observe(s_.world, s_.map, seen.shapes, eo, op_, std::move(spare_volume_)); });
    if (visibility_) {
      const VisibilityStats v = clock_.time("visibility", [&] { return visibility_->apply(obs, seen.shapes); });
      line["unseen"] = {{"boxes", v.boxes_dropped}, {"voxels", v.voxels_freed}};
    }
    if (cameras_) clock_.time("cameras", [&] { cameras_->render(obs, seen.shapes); });
    PlanningStack::Step step = clock_.time("plan", [&] { return stack_.run(std::move(obs)); });
    if (step.estimate.occupancy) spare_volume_ = std::move(*step.estimate.occupancy);  // the next observation's buffers
    // The plan starts from the pose it was made for; the controller tracks it from where it is now.
    reference_ = worldReference(step.plan.trajectory, seen.ego, seen.t);
    if (seen.t < t) line["observed_t"] = seen.t;
    line["plan"] = nlohmann::json::array();
    for (std::size_t p = 1; p < reference_.size(); ++p) line["plan"].push_back({reference_.points[p].x, reference_.points[p].y});
    if (step.plan.chosen >= 0) {
      const auto& c = step.plan.costs;
      line["cost"] = c.total[step.plan.chosen];
      for (std::size_t term = 0; term < c.terms.size(); ++term) line["cost_terms"][c.terms[term]] = c.values[term][step.plan.chosen];
    }
    line["command"] = std::string(toString(eo.route.command));
    if (!eo.stop_walls.empty()) line["stop_wall"] = true;
  }

  // The controller moves the ego for step k; SUMO places it and steps its traffic.
  void advance(int k) {
    const double t = k * kStep;
    clock_.time("sumo", [&] {
      holdStopped(*sim_, s_, t, held_);
      scriptLaneChanges(*sim_, s_.config, t, changed_);
      pinParked(*sim_, s_);
      applySignalProgrammes(*sim_, s_, t);
    });
    previous_ = ego_;
    ego_ = clock_.time("control", [&] { return controller_->step(ego_, reference_, t, kStep); });
    clock_.time("sumo", [&] {
      sim_->moveVehicle(kEgo, bodyCentre(ego_), ego_.yaw, ego_.speed, /*keep_route=*/true);
      sim_->step();
      updateTraffic(k + 1);
      signals_ = sim_->signalsAhead(kEgo);
    });
  }

  // The step's metrics into the episode and its time-series line; true when the episode ends.
  bool measure(double t, nlohmann::json& line) {
    const PolylinePoint on_route = projectOntoPolyline(s_.route_centreline, bodyCentre(ego_));
    progress_ = std::max(progress_, on_route.s - s_.config.ego.position);
    const StepState st{t, ego_, progress_, on_route.lateral, speed_limit_};
    r_.steps.push_back(st);
    const auto fresh = detectCollisions(st, shapes_, s_.world, hit_);
    r_.collisions.insert(r_.collisions.end(), fresh.begin(), fresh.end());
    r_.ttc.push_back(timeToCollision(ego_, shapes_, scoring_.ttc_horizon_s));
    r_.on_drivable.push_back(onDrivable(ego_, s_.world, scoring_.drivable_tolerance_m));
    const Eigen::Vector2d moved = bodyCentre(ego_) - bodyCentre(previous_);
    r_.wrong_way_m.push_back(wrongWayDistance(s_.net, bodyCentre(ego_), moved));
    updateFrontArc();
    triggerCrossings(t, line);
    const bool red = red_lights_.update(signals_, front_arc_, [&](const std::string& tls, int link) {
      const std::string state = sim_->trafficLightState(tls);
      return link >= 0 && link < static_cast<int>(state.size()) ? state[static_cast<std::size_t>(link)] : 'G';
    });
    r_.red_light_violations = red_lights_.violations();
    line.update({{"x", ego_.x}, {"y", ego_.y}, {"yaw", ego_.yaw}, {"speed", ego_.speed},
                 {"acceleration", ego_.acceleration}, {"steering", ego_.steering}, {"progress_m", progress_},
                 {"lateral_m", on_route.lateral}, {"on_drivable", r_.on_drivable.back()}});
    if (std::isfinite(r_.ttc.back())) line["ttc_s"] = r_.ttc.back();
    const double nearest = nearestActorDistance(ego_, shapes_);
    r_.nearest_actor_m.push_back(nearest);
    if (std::isfinite(nearest)) line["nearest_actor_m"] = nearest;
    if (!signals_.empty()) line["signal"] = {{"tls", signals_[0].tls}, {"distance", signals_[0].distance}, {"state", std::string(1, signals_[0].state)}};
    if (red) line["red_light_violation"] = true;
    if (r_.wrong_way_m.back() > 0) line["wrong_way_m"] = r_.wrong_way_m.back();
    line["actors"] = actorsJson(shapes_, ego_, params_.series_actor_range_m);
    for (const auto& c : fresh) {
      line["collisions"].push_back(
          {{"object", c.object}, {"kind", toString(c.kind)}, {"at_fault", c.at_fault}, {"inside_box", c.inside_box}});
    }
    return ended(fresh);
  }

  bool ended(const std::vector<Collision>& fresh) {
    if (progress_ >= s_.route_length - 1.0) {
      r_.end_reason = "route_completed";
      return true;
    }
    const bool crash = std::any_of(fresh.begin(), fresh.end(), [](const Collision& c) { return c.at_fault; });
    if (crash && params_.end_on_collision) r_.end_reason = "collision";
    return crash && params_.end_on_collision;
  }

  const BuiltScenario& s_;
  const PlanningStack& stack_;
  const ClosedLoopParams& params_;
  const ScoringConfig& scoring_;
  const ExpertRun& expert_;
  EpisodeResult r_;
  StageClock clock_;
  std::unique_ptr<Controller> controller_;
  std::unique_ptr<TrafficSim> sim_;
  bool replay_ = false;
  ObserveParams op_;
  std::optional<ObservationCameras> cameras_;  // a camera source's images, rendered at each replan
  std::optional<VisibilityFilter> visibility_;
  BicycleState ego_, previous_;
  std::vector<Walker> walkers_;  // the world's, with the start times of triggered crossings
  std::vector<ActorShape> shapes_;
  std::vector<TrafficSim::SignalAhead> signals_;
  std::deque<Sensed> sensed_;
  OccupancyVolume spare_volume_;
  RedLightMonitor red_lights_;
  double speed_limit_ = 0.0, progress_ = 0.0, front_arc_ = 0.0;
  std::set<std::string> held_, changed_;
  std::map<std::string, bool> hit_;
  Trajectory reference_;
};

}  // namespace

EpisodeResult runEpisode(const BuiltScenario& s, const PlanningStack& stack, const ClosedLoopParams& params,
                         const ScoringConfig& scoring, const ExpertRun& expert) {
  if (!stack.available()) throw std::invalid_argument("closed loop: the row cannot run here: " + stack.missing());
  return Episode(s, stack, params, scoring, expert).run();
}

}  // namespace occloop
