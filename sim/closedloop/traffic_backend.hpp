#pragma once
// Traffic backends (a registry): what the ego meets in a closed-loop episode, nuPlan's
// "observation of the agents" side of the simulation. A backend moves the other road users one
// simulation step at a time, given where the loop has put the ego, and says which traffic lights
// lie ahead of it:
//   sumo_reactive  SUMO's drivers see the ego (placed every step on its own route), follow it and
//                  brake for it
//   sumo_replay    the ego meets the traffic of the expert's run (SUMO driving the ego's route),
//                  replayed by position whatever the ego does; SUMO still runs the lights
//   log_replay     every annotated agent of a logged scene along its interpolated track
//                  (log_traffic.hpp), whatever the ego does: nuPlan's non-reactive agents
// A scenario's `mode` (reactive / non_reactive) names one of the two unless the experiment's
// `params.traffic` names a backend itself.
//
//   auto traffic = makeTrafficBackend(name, {&scenario, &expert});
//   BicycleState ego = traffic->start();
//   for (k...) { traffic->beginStep(k); ego = control(...); traffic->finishStep(k, ego); traffic->shapes(); }

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/registry/registry.hpp"
#include "planning/control/kinematic_bicycle.hpp"
#include "sim/closedloop/scenario.hpp"
#include "sim/traffic/traffic_sim.hpp"
#include "sim/world/actor_shapes.hpp"

namespace occloop {

constexpr double kSimulationStep = 0.1;  // s: the closed loop's simulation step (SUMO's)
constexpr const char* kEgoId = "ego";    // the ego's id in SUMO and in the recorded traffic

// The expert: SUMO driving the ego's route itself from the same start for the scenario's
// duration. How far it gets is the reference for progress; its traffic is what sumo_replay
// replays.
struct ExpertRun {
  double progress_m = 0.0;
  // traffic[k]: every actor but the ego after k steps of 0.1 s from the ego's start (k = 0: at it);
  // recorded for non_reactive scenarios only (reactive ones never replay it)
  std::vector<std::vector<ActorState>> traffic;
};

class TrafficBackend {
 public:
  virtual ~TrafficBackend() = default;
  virtual std::string name() const = 0;
  // Brings the traffic to the episode's start (warm-up, the scenario's actors, the ego inserted)
  // and returns the ego's state there (rear axle). Throws std::runtime_error when the ego cannot
  // be inserted.
  virtual BicycleState start() = 0;
  // Step k (time k x kSimulationStep) begins: what the scenario scripts for then comes due.
  virtual void beginStep(int k) = 0;
  // The loop has moved the ego to `ego` in step k: the traffic moves to step k + 1.
  virtual void finishStep(int k, const BicycleState& ego) = 0;
  // Every road user's exact shape now, the ego left out.
  virtual const std::vector<ActorShape>& shapes() const = 0;
  // The traffic lights ahead of the ego now (none where the backend has none), and a light's
  // state ('G' for a link the light does not have).
  virtual std::vector<TrafficSim::SignalAhead> signalsAhead() const { return {}; }
  virtual char signalState(const std::string& tls, int link) const;
  // Walker `walker` of the world starts its crossing now (`t`: the episode's time; a backend with
  // a clock of its own starts it by that). The shapes show it from the next step on.
  virtual void startWalker(std::size_t walker, double t) = 0;
};

class LoggedTracks;

// What a backend is built from: a SUMO scenario and the expert's run (sumo_replay replays its
// traffic), or a log's tracks with the ego's logged start (log_replay).
struct TrafficContext {
  const BuiltScenario* scenario = nullptr;
  const ExpertRun* expert = nullptr;
  const LoggedTracks* tracks = nullptr;
  double log_start_s = 0.0;              // the episode's t = 0 on the log's clock
  std::optional<BicycleState> ego_start;  // the ego's logged state there
};

using TrafficFactory = std::function<std::unique_ptr<TrafficBackend>(const TrafficContext&)>;
Registry<TrafficFactory>& trafficRegistry();
void registerBuiltinTraffic();
std::vector<std::string> trafficBackendNames();  // built-ins included
// Throws std::invalid_argument listing the registry's names for a name it does not hold, and
// for a context the backend cannot run on (sumo_replay without the expert's traffic).
std::unique_ptr<TrafficBackend> makeTrafficBackend(const std::string& name, const TrafficContext& context);

// The ego's rear-axle state from its body-centred actor state, and the body's centre of a state.
BicycleState bicycleOf(const ActorState& actor);
Eigen::Vector2d bodyCentre(const BicycleState& state);

// The backend an episode of `scenario` uses: `configured` (the experiment's params.traffic), or
// where that is "scenario", the scenario's mode (reactive: sumo_reactive, non_reactive: sumo_replay).
std::string trafficBackendFor(const ScenarioConfig& scenario, const std::string& configured);

}  // namespace occloop
