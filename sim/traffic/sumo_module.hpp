#pragma once
// The SUMO module: the code that calls libsumo, in a shared library of its own,
// liboccloop_sumo.so beside liboccloop_sim.so (sim/traffic/libsumo_traffic_sim.cpp). libsumo
// brings about 220 libraries (GDAL, OpenSceneGraph, FOX, FFmpeg, PROJ, ...) whose loading cost
// every process about 140 ms before main; a process loads the module the first time it opens a
// TrafficSim or asks for libsumo's version, so the commands and tests that run no SUMO simulation
// start without it.
//
// This header is the module's whole interface, declared without libsumo's headers.

#include <memory>
#include <string>

#include "sim/traffic/traffic_sim.hpp"

namespace occloop {

struct SumoModule {
  // Starts SUMO on the scenario (TrafficSim::open's contract; the one-simulation guard is the caller's).
  std::unique_ptr<TrafficSim> (*open)(const SumoScenarioFiles&, const TrafficSimParams&);
  std::string (*version)();  // e.g. "SUMO 1.15.0"
};

// The module's one exported symbol (extern "C", so that dlsym finds it by this name).
inline constexpr const char* kSumoModuleEntry = "occloop_sumo_module";
inline constexpr const char* kSumoModuleFile = "liboccloop_sumo.so";

// The loaded module (loaded on the first call, thread-safe); throws std::runtime_error naming the
// file and the loader's reason where it cannot be loaded.
const SumoModule& sumoModule();

}  // namespace occloop
