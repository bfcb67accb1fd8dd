#include "sim/closedloop/sumo_traffic.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include "core/formats/file_io.hpp"
#include "core/formats/file_lock.hpp"
#include "core/formats/json_io.hpp"
#include "core/geometry/polyline.hpp"
#include "core/log/log.hpp"
#include "core/vehicle/vehicle_params.hpp"
#include "sim/closedloop/traffic_signals.hpp"
#include "sim/world/observe.hpp"

namespace occloop {
namespace {

std::unique_ptr<TrafficSim> openSim(const BuiltScenario& s) { return TrafficSim::open(s.files, closedLoopTrafficParams(s.config.seed)); }

// The traffic alone for the scenario's warm-up (random trips fill the net; programmed lights run
// their programme at the episode's negative times), so that the episode starts in traffic.
void warmUp(TrafficSim& sim, const BuiltScenario& s) {
  const double warmup = s.config.warmupSeconds();
  const int steps = static_cast<int>(std::lround(warmup / kSimulationStep));
  for (int k = 0; k < steps; ++k) {
    applySignalProgrammes(sim, s, k * kSimulationStep - warmup);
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

// Inserts the ego at its start (SUMO's departPos is the front bumper's) and steps until it is in.
ActorState insertEgo(TrafficSim& sim, const ScenarioConfig& c, bool external) {
  TrafficSim::VehicleSpawn v;
  v.id = kEgoId;
  v.type_id = kEgoId;
  v.route_edges = c.ego.route;
  v.depart = sim.time();
  v.position = c.ego.position + 0.5 * egoVehicle().length;
  v.speed = c.ego.speed;
  v.lane = c.ego.lane;
  sim.addVehicle(v);
  for (int k = 0; k < 100 && !sim.actor(kEgoId); ++k) sim.step();
  const auto ego = sim.actor(kEgoId);
  if (!ego) throw std::runtime_error("scenario '" + c.name + "': the ego could not be inserted at its start within 10 s");
  if (external) sim.setExternal(kEgoId);
  return *ego;
}

// What the scenario scripts for a step: actors whose stop time has come stand still from then on
// (each once), and so do the stand-ins (an actor that stops at a position gets its stop as soon
// as it is in the simulation); scripted lane changes whose time has come (each once; one that has
// left the simulation is skipped); parked actors held at their poses (placed again every step:
// SUMO would move them back); the programmed lights' states.
class ScenarioScript {
 public:
  explicit ScenarioScript(const BuiltScenario& s) : s_(s) {}

  void apply(TrafficSim& sim, double t) {
    holdStopped(sim, t);
    scriptLaneChanges(sim, t);
    for (const auto& p : s_.parked) {
      if (sim.actor(p.id)) sim.moveVehicle(p.id, p.center, p.yaw, 0.0);
    }
    applySignalProgrammes(sim, s_, t);
  }

 private:
  void holdStopped(TrafficSim& sim, double t) {
    const auto hold = [&](const std::string& id) {
      if (held_.count(id) || !sim.actor(id)) return;
      sim.holdSpeed(id, 0.0);
      held_.insert(id);
    };
    for (const auto& a : s_.config.actors) {
      const std::optional<double> stop = a.parked() ? 0.0 : a.stop_at;
      if (stop && *stop <= t + 1e-9) hold(a.id);
      if (a.stop_position && !held_.count(a.id) && sim.actor(a.id)) {
        sim.stopAt(a.id, a.stopEdge(), *a.stop_position, a.lane_change ? a.lane_change->lane : a.lane);
        held_.insert(a.id);
      }
    }
    for (const auto& st : s_.stand_ins) hold(st.type_id);
  }

  void scriptLaneChanges(TrafficSim& sim, double t) {
    for (const auto& a : s_.config.actors) {
      if (!a.lane_change || a.lane_change->at > t + 1e-9 || changed_.count(a.id) || !sim.actor(a.id)) continue;
      sim.forceLaneChange(a.id, a.lane_change->lane, a.lane_change->duration);
      changed_.insert(a.id);
    }
  }

  const BuiltScenario& s_;
  std::set<std::string> held_, changed_;
};

// SUMO brought to the episode's start: warmed up, the actors spawned, the lights at t = 0, the
// ego inserted (external: moved by the loop from then on, not by SUMO).
ActorState startSumo(TrafficSim& sim, const BuiltScenario& s, bool external) {
  warmUp(sim, s);
  spawnActors(sim, s);
  applySignalProgrammes(sim, s, 0.0);
  return insertEgo(sim, s.config, external);
}

// sumo_reactive and sumo_replay: one SUMO session placing the ego every step; the actors the ego
// meets are SUMO's (reactive) or the expert run's at the same step (replay).
class SumoTraffic : public TrafficBackend {
 public:
  SumoTraffic(const BuiltScenario& s, const ExpertRun* replay)
      : s_(s), replay_(replay), sim_(openSim(s)), script_(s), walkers_(s.world.walkers) {}

  std::string name() const override { return replay_ ? "sumo_replay" : "sumo_reactive"; }

  BicycleState start() override {
    const BicycleState ego = bicycleOf(startSumo(*sim_, s_, /*external=*/true));
    updateShapes(0);
    return ego;
  }

  void beginStep(int k) override { script_.apply(*sim_, k * kSimulationStep); }

  void finishStep(int k, const BicycleState& ego) override {
    sim_->moveVehicle(kEgoId, bodyCentre(ego), ego.yaw, ego.speed, /*keep_route=*/true);
    sim_->step();
    updateShapes(k + 1);
  }

  const std::vector<ActorShape>& shapes() const override { return shapes_; }
  std::vector<TrafficSim::SignalAhead> signalsAhead() const override { return sim_->signalsAhead(kEgoId); }

  char signalState(const std::string& tls, int link) const override {
    const std::string state = sim_->trafficLightState(tls);
    return link >= 0 && link < static_cast<int>(state.size()) ? state[static_cast<std::size_t>(link)] : 'G';
  }

  // The walkers move by the replayed run's clock (replay) or SUMO's less the warm-up (reactive).
  void startWalker(std::size_t walker, double t) override { walkers_.at(walker).start_time = replay_ ? t : walkerClock(); }

 private:
  double walkerClock() const { return sim_->time() - s_.config.warmupSeconds(); }

  void updateShapes(int k) {
    if (!replay_) {
      shapes_ = sceneShapes(walkers_, sim_->actors(), walkerClock(), kEgoId);
      return;
    }
    const auto& rec = replay_->traffic[std::min<std::size_t>(static_cast<std::size_t>(k), replay_->traffic.size() - 1)];
    shapes_ = sceneShapes(walkers_, rec, k * kSimulationStep, kEgoId);
  }

  const BuiltScenario& s_;
  const ExpertRun* replay_;  // the run whose traffic is replayed; null: reactive
  std::unique_ptr<TrafficSim> sim_;
  ScenarioScript script_;
  std::vector<Walker> walkers_;  // the world's, with the start times of triggered crossings
  std::vector<ActorShape> shapes_;
};

const BuiltScenario& scenarioOf(const TrafficContext& c, const char* backend) {
  if (!c.scenario) throw std::invalid_argument(std::string("traffic backend '") + backend + "' needs a SUMO scenario");
  return *c.scenario;
}

}  // namespace

TrafficSimParams closedLoopTrafficParams(std::uint64_t seed) {
  TrafficSimParams p;
  p.step_length = kSimulationStep;
  p.seed = seed;
  p.collision_action = "none";  // collisions are the metrics' to judge, not SUMO's to resolve
  p.extra_args = {"--time-to-teleport", "-1"};
  return p;
}

void registerSumoTraffic() {
  trafficRegistry().add("sumo_reactive", [](const TrafficContext& c) -> std::unique_ptr<TrafficBackend> {
    return std::make_unique<SumoTraffic>(scenarioOf(c, "sumo_reactive"), nullptr);
  });
  trafficRegistry().add("sumo_replay", [](const TrafficContext& c) -> std::unique_ptr<TrafficBackend> {
    const BuiltScenario& s = scenarioOf(c, "sumo_replay");
    if (!c.expert || c.expert->traffic.empty()) {
      throw std::invalid_argument("scenario '" + s.config.name + "': sumo_replay (non_reactive) needs the expert's recorded traffic");
    }
    return std::make_unique<SumoTraffic>(s, c.expert);
  });
}

ExpertRun recordExpert(const BuiltScenario& s) {
  auto sim = openSim(s);
  startSumo(*sim, s, /*external=*/false);
  ScenarioScript script(s);
  const double start = s.config.ego.position;
  ExpertRun run;
  const bool record = s.config.mode == "non_reactive";
  const auto recordTraffic = [&] {
    if (!record) return;
    auto actors = sim->actors();
    actors.erase(std::remove_if(actors.begin(), actors.end(), [](const ActorState& a) { return a.id == kEgoId; }),
                 actors.end());
    run.traffic.push_back(std::move(actors));
  };
  recordTraffic();
  bool arrived = false;
  const int steps = static_cast<int>(std::lround(s.config.duration / kSimulationStep));
  for (int k = 0; k < steps; ++k) {
    script.apply(*sim, k * kSimulationStep);
    sim->step();
    recordTraffic();
    const auto ego = sim->actor(kEgoId);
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

}  // namespace occloop
