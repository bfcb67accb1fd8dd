// The SUMO module (sim/traffic/sumo_module.hpp): TrafficSim on libsumo, the only code of the
// project that calls libsumo, built into liboccloop_sumo.so.

#include <fmt/format.h>
#include <libsumo/libsumo.h>

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "sim/traffic/sumo_environment.hpp"
#include "sim/traffic/sumo_module.hpp"

namespace occloop {
namespace fs = std::filesystem;

namespace {

void requireFile(const fs::path& p, const char* what) {
  if (!fs::exists(p)) throw std::runtime_error(std::string(what) + " not found: " + p.string());
}

std::string joinPaths(const std::vector<fs::path>& paths) {
  std::string s;
  for (const auto& p : paths) {
    if (!s.empty()) s.push_back(',');
    s.append(p.string());
  }
  return s;
}

// SUMO's command line for the scenario; throws naming a missing file.
std::vector<std::string> sumoCommand(const SumoScenarioFiles& files, const TrafficSimParams& params) {
  std::vector<std::string> cmd = {"sumo"};
  if (!files.sumocfg.empty()) {
    requireFile(files.sumocfg, "SUMO config");
    cmd.insert(cmd.end(), {"-c", files.sumocfg.string()});
  } else {
    if (files.net.empty()) throw std::invalid_argument("TrafficSim: give a .sumocfg or a net file");
    requireFile(files.net, "SUMO net");
    cmd.insert(cmd.end(), {"-n", files.net.string()});
    for (const auto& r : files.routes) requireFile(r, "SUMO route file");
    for (const auto& a : files.additional) requireFile(a, "SUMO additional file");
    if (!files.routes.empty()) cmd.insert(cmd.end(), {"-r", joinPaths(files.routes)});
    if (!files.additional.empty()) cmd.insert(cmd.end(), {"-a", joinPaths(files.additional)});
  }
  cmd.insert(cmd.end(), {"--step-length", std::to_string(params.step_length), "--seed", std::to_string(params.seed),
                         "--collision.action", params.collision_action, "--collision.check-junctions",
                         params.check_junction_collisions ? "true" : "false", "--no-step-log", "true",
                         "--no-warnings", "true", "--duration-log.disable", "true", "--xml-validation", "never",
                         "--xml-validation.net", "never", "--xml-validation.routes", "never"});
  cmd.insert(cmd.end(), params.extra_args.begin(), params.extra_args.end());
  return cmd;
}

// Vehicles and persons answer the same getters (libsumo::Vehicle, libsumo::Person). SUMO reports
// the front of either; the body centre lies half a length behind it.
template <class Api>
ActorState stateOf(const std::string& id, ActorKind kind) {
  ActorState s;
  s.id = id;
  s.kind = kind;
  s.type_id = Api::getTypeID(id);
  s.vehicle_class = Api::getVehicleClass(id);
  const auto p = Api::getPosition3D(id);
  s.yaw = yawFromSumoAngle(Api::getAngle(id));
  s.length = Api::getLength(id);
  s.width = Api::getWidth(id);
  s.height = Api::getHeight(id);
  s.speed = Api::getSpeed(id);
  if constexpr (std::is_same_v<Api, libsumo::Vehicle>) s.acceleration = Api::getAcceleration(id);
  const Eigen::Vector2d back = Eigen::Vector2d(p.x, p.y) - 0.5 * s.length * Eigen::Vector2d(std::cos(s.yaw), std::sin(s.yaw));
  s.center = Eigen::Vector3d(back.x(), back.y(), p.z);
  return s;
}

bool routeExists(const std::string& id) {
  const std::vector<std::string> ids = libsumo::Route::getIDList();
  return std::find(ids.begin(), ids.end(), id) != ids.end();
}

ActorState vehicleState(const std::string& id) { return stateOf<libsumo::Vehicle>(id, ActorKind::Vehicle); }
ActorState personState(const std::string& id) { return stateOf<libsumo::Person>(id, ActorKind::Person); }

class LibsumoTrafficSim final : public TrafficSim {
 public:
  explicit LibsumoTrafficSim(const TrafficSimParams& params) : TrafficSim(params) {}
  ~LibsumoTrafficSim() override {
    try {
      libsumo::Simulation::close();
    } catch (...) {
    }
  }

  double time() const override { return libsumo::Simulation::getTime(); }
  void step() override { libsumo::Simulation::step(); }
  std::vector<ActorState> actors() const override;
  std::optional<ActorState> actor(const std::string& id) const override;
  std::vector<TrafficCollision> collisions() const override;
  int expectedVehicles() const override { return libsumo::Simulation::getMinExpectedNumber(); }
  std::vector<std::string> edgeIds() const override;
  Route findRoute(const std::string& from, const std::string& to, const std::string& type) const override;
  void addEgo(const std::string& id, const std::vector<std::string>& route_edges, const std::string& type_id,
              bool external) override;
  void addVehicle(const VehicleSpawn& spawn) override;
  void removeVehicle(const std::string& id) override;
  void holdSpeed(const std::string& id, double speed) override;
  void stopAt(const std::string& id, const std::string& edge, double position, int lane) override;
  void forceLaneChange(const std::string& id, int lane, double duration) override;
  void setExternal(const std::string& id) override;
  void moveVehicle(const std::string& id, const Eigen::Vector2d& center, double yaw, double speed,
                   bool keep_route) override;
  std::vector<SignalAhead> signalsAhead(const std::string& vehicle_id) const override;
  std::string trafficLightState(const std::string& tls) const override;
  void setTrafficLightState(const std::string& tls, const std::string& state) override;
};

std::vector<ActorState> LibsumoTrafficSim::actors() const {
  std::vector<std::string> vehicles = libsumo::Vehicle::getIDList(), persons = libsumo::Person::getIDList();
  std::sort(vehicles.begin(), vehicles.end());
  std::sort(persons.begin(), persons.end());
  std::vector<ActorState> out;
  out.reserve(vehicles.size() + persons.size());
  for (const auto& id : vehicles) out.push_back(vehicleState(id));
  for (const auto& id : persons) out.push_back(personState(id));
  return out;
}

std::optional<ActorState> LibsumoTrafficSim::actor(const std::string& id) const {
  const auto v = libsumo::Vehicle::getIDList();
  if (std::find(v.begin(), v.end(), id) != v.end()) return vehicleState(id);
  const auto p = libsumo::Person::getIDList();
  if (std::find(p.begin(), p.end(), id) != p.end()) return personState(id);
  return std::nullopt;
}

std::vector<TrafficCollision> LibsumoTrafficSim::collisions() const {
  std::vector<TrafficCollision> out;
  for (const auto& c : libsumo::Simulation::getCollisions()) out.push_back({c.collider, c.victim, c.type, c.lane, c.pos});
  return out;
}

TrafficSim::Route LibsumoTrafficSim::findRoute(const std::string& from, const std::string& to,
                                               const std::string& type) const {
  try {
    const libsumo::TraCIStage stage = libsumo::Simulation::findRoute(from, to, type);
    return {stage.edges, stage.length};
  } catch (const libsumo::TraCIException&) {
    return {};
  }
}

std::vector<std::string> LibsumoTrafficSim::edgeIds() const {
  std::vector<std::string> out;
  for (const auto& e : libsumo::Edge::getIDList()) {
    if (!e.empty() && e[0] != ':') out.push_back(e);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void LibsumoTrafficSim::addEgo(const std::string& id, const std::vector<std::string>& route_edges,
                               const std::string& type_id, bool external) {
  try {
    // A later ego of the same id (after removeVehicle) gets a route of its own.
    std::string route = id + "_route";
    for (int n = 2; routeExists(route); ++n) route = fmt::format("{}_route{}", id, n);
    libsumo::Route::add(route, route_edges);
    libsumo::Vehicle::add(id, route, type_id, "now");
    if (external) {
      libsumo::Vehicle::setSpeedMode(id, 0);
      libsumo::Vehicle::setLaneChangeMode(id, 0);
    }
  } catch (const libsumo::TraCIException& e) {
    throw std::runtime_error("TrafficSim: cannot add ego '" + id + "': " + e.what());
  }
}

void LibsumoTrafficSim::addVehicle(const VehicleSpawn& v) {
  try {
    const std::string route = v.id + "_route";
    libsumo::Route::add(route, v.route_edges);
    libsumo::Vehicle::add(v.id, route, v.type_id, fmt::format("{}", v.depart), std::to_string(v.lane),
                          fmt::format("{}", v.position), fmt::format("{}", v.speed));
  } catch (const libsumo::TraCIException& e) {
    throw std::runtime_error("TrafficSim: cannot add vehicle '" + v.id + "': " + e.what());
  }
}

void LibsumoTrafficSim::removeVehicle(const std::string& id) {
  try {
    libsumo::Vehicle::remove(id);
  } catch (const libsumo::TraCIException& e) {
    throw std::runtime_error("TrafficSim: cannot remove '" + id + "': " + e.what());
  }
}

void LibsumoTrafficSim::holdSpeed(const std::string& id, double speed) {
  try {
    libsumo::Vehicle::setSpeed(id, std::max(0.0, speed));
  } catch (const libsumo::TraCIException& e) {
    throw std::runtime_error("TrafficSim: cannot hold '" + id + "': " + e.what());
  }
}

void LibsumoTrafficSim::stopAt(const std::string& id, const std::string& edge, double position, int lane) {
  constexpr double kForGood = 1e7;  // s: a stop that outlasts any episode
  try {
    libsumo::Vehicle::setStop(id, edge, position, lane, kForGood);
  } catch (const libsumo::TraCIException& e) {
    throw std::runtime_error(fmt::format("TrafficSim: '{}' cannot stop at {:.1f} m of '{}' lane {}: {}", id, position,
                                         edge, lane, e.what()));
  }
}

void LibsumoTrafficSim::forceLaneChange(const std::string& id, int lane, double duration) {
  constexpr int kAvoidImmediateCollisionsOnly = 0b0100000000;  // laneChangeMode bits 8-9 = 1, the rest 0
  try {
    libsumo::Vehicle::setLaneChangeMode(id, kAvoidImmediateCollisionsOnly);
    libsumo::Vehicle::changeLane(id, lane, duration);
  } catch (const libsumo::TraCIException& e) {
    throw std::runtime_error("TrafficSim: cannot change the lane of '" + id + "': " + e.what());
  }
}

std::vector<TrafficSim::SignalAhead> LibsumoTrafficSim::signalsAhead(const std::string& id) const {
  std::vector<SignalAhead> out;
  try {
    for (const auto& n : libsumo::Vehicle::getNextTLS(id)) out.push_back({n.id, n.tlIndex, n.dist, n.state});
  } catch (const libsumo::TraCIException& e) {
    throw std::runtime_error("TrafficSim: no signals for '" + id + "': " + e.what());
  }
  return out;
}

std::string LibsumoTrafficSim::trafficLightState(const std::string& tls) const {
  try {
    return libsumo::TrafficLight::getRedYellowGreenState(tls);
  } catch (const libsumo::TraCIException& e) {
    throw std::runtime_error("TrafficSim: no traffic light '" + tls + "': " + e.what());
  }
}

void LibsumoTrafficSim::setTrafficLightState(const std::string& tls, const std::string& state) {
  try {
    libsumo::TrafficLight::setRedYellowGreenState(tls, state);
  } catch (const libsumo::TraCIException& e) {
    throw std::runtime_error("TrafficSim: cannot set traffic light '" + tls + "' to '" + state + "': " + e.what());
  }
}

void LibsumoTrafficSim::setExternal(const std::string& id) {
  try {
    libsumo::Vehicle::setSpeedMode(id, 0);
    libsumo::Vehicle::setLaneChangeMode(id, 0);
  } catch (const libsumo::TraCIException& e) {
    throw std::runtime_error("TrafficSim: cannot take over '" + id + "': " + e.what());
  }
}

void LibsumoTrafficSim::moveVehicle(const std::string& id, const Eigen::Vector2d& center, double yaw, double speed,
                                    bool keep_route) {
  try {
    const double length = libsumo::Vehicle::getLength(id);
    const Eigen::Vector2d front = center + 0.5 * length * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    // keepRoute bit1: exactly this position, also off the road; bit0: mapped onto the vehicle's
    // own route (so that SUMO's route progress and next-TLS queries follow it).
    libsumo::Vehicle::moveToXY(id, "", -1, front.x(), front.y(), sumoAngleFromYaw(yaw), keep_route ? 3 : 2);
    libsumo::Vehicle::setSpeed(id, std::max(0.0, speed));
  } catch (const libsumo::TraCIException& e) {
    throw std::runtime_error("TrafficSim: cannot move '" + id + "': " + e.what());
  }
}

std::unique_ptr<TrafficSim> openSumo(const SumoScenarioFiles& files, const TrafficSimParams& params) {
  // Made before SUMO starts, so that a start that fails half-way is closed again.
  auto sim = std::make_unique<LibsumoTrafficSim>(params);
  try {
    ensureSumoHome();
    libsumo::Simulation::start(sumoCommand(files, params));
  } catch (const std::logic_error&) {
    throw;
  } catch (const std::exception& e) {
    const std::string what = files.sumocfg.empty() ? files.net.string() + " / " + joinPaths(files.routes)
                                                   : files.sumocfg.string();
    throw std::runtime_error("SUMO could not load " + what + ": " + e.what());
  }
  return sim;
}

std::string sumoVersion() { return libsumo::Simulation::getVersion().second; }

}  // namespace
}  // namespace occloop

extern "C" __attribute__((visibility("default"))) const occloop::SumoModule* occloop_sumo_module() {
  static const occloop::SumoModule module{&occloop::openSumo, &occloop::sumoVersion};
  return &module;
}
