#include "sim/traffic/traffic_sim.hpp"

#include <atomic>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "core/process/plugin_module.hpp"
#include "sim/traffic/sumo_module.hpp"

namespace occloop {

namespace {
std::atomic<bool> g_open{false};
}  // namespace

double yawFromSumoAngle(double angle_deg) {
  double yaw = (90.0 - angle_deg) * M_PI / 180.0;
  yaw = std::remainder(yaw, 2 * M_PI);
  return yaw;
}

double sumoAngleFromYaw(double yaw) {
  double a = 90.0 - yaw * 180.0 / M_PI;
  a = std::fmod(a, 360.0);
  if (a < 0) a += 360.0;
  return a;
}

Eigen::Vector2d ActorState::frontBumper() const {
  return center.head<2>() + 0.5 * length * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
}

const SumoModule& sumoModule() {
  // A failed load throws out of call_once, which leaves it to be tried again by the next call.
  static std::once_flag once;
  static const SumoModule* module = nullptr;
  std::call_once(once, [] {
    using Entry = const SumoModule* (*)();
    // The module lies beside this library (liboccloop_sim.so).
    auto entry = reinterpret_cast<Entry>(loadModuleEntry(reinterpret_cast<const void*>(&yawFromSumoAngle),
                                                         kSumoModuleFile, kSumoModuleEntry, "SUMO traffic, libsumo"));
    module = entry();
  });
  return *module;
}

std::unique_ptr<TrafficSim> TrafficSim::open(const SumoScenarioFiles& files, const TrafficSimParams& params) {
  if (g_open.exchange(true)) {
    throw std::logic_error("a TrafficSim is already open in this process (libsumo runs one simulation per process)");
  }
  try {
    return sumoModule().open(files, params);
  } catch (...) {
    g_open = false;
    throw;
  }
}

TrafficSim::~TrafficSim() { g_open = false; }

void TrafficSim::stepUntil(double t) {
  while (time() + 1e-9 < t) step();
}

}  // namespace occloop
