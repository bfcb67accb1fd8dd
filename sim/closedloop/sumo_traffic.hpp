#pragma once
// The SUMO traffic backends (sumo_reactive, sumo_replay; traffic_backend.hpp) and the expert's
// run they share: SUMO steps at 0.1 s; the scenario's warm-up fills the net with its random
// trips, its actors are spawned, held, made to change lanes and its lights programmed as it
// scripts; the ego is placed every step on its own route (moveToXY), so SUMO's drivers see it.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "sim/closedloop/traffic_backend.hpp"
#include "sim/traffic/traffic_sim.hpp"

namespace occloop {

// SUMO's parameters for a closed-loop episode with `seed`: 0.1 s steps, collisions left to the
// metrics, and no teleporting. SUMO takes a vehicle that has waited longer than its time-to-teleport
// (300 s by default) off its lane, the ego too however it is placed; with one edge of route left
// the ego leaves the simulation, so an ego standing that long at a light or in a jam would end its
// episode. No vehicle waits that long in the library's episodes (warm-up and duration < 300 s).
TrafficSimParams closedLoopTrafficParams(std::uint64_t seed);

// Records the expert's run of `scenario` (its traffic only for non_reactive scenarios).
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

// Adds sumo_reactive and sumo_replay to the traffic registry.
void registerSumoTraffic();

}  // namespace occloop
