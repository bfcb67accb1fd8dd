#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "sim/closedloop/scenario.hpp"

// Reading a scenario file: the YAML, the checks that need no road network, and the small parts of
// the format (a traffic-light programme's state, the criteria's names). What needs the network
// (names of edges and lanes, positions, building the world) is in scenario.cpp. Apart from the
// project's core this file needs only headers, so the fuzz target of the scenario loader
// (fuzz/fuzz_scenario.cpp) builds it in the sanitizer tree.

namespace occloop {
namespace fs = std::filesystem;

void scenarioKeyError(const fs::path& file, const std::string& key, const std::string& what) {
  throw ConfigError(file.string() + ": " + key + ": " + what);
}

std::string TrafficLightProgramme::stateAt(double t, int links) const {
  double cycle = 0.0;
  for (const auto& p : phases) cycle += p.duration;
  double into = std::fmod(t + offset, cycle);
  if (into < 0) into += cycle;
  std::size_t k = 0;
  while (k + 1 < phases.size() && into >= phases[k].duration) into -= phases[k++].duration;
  const std::string& st = phases[k].state;
  return st.size() == 1 ? std::string(static_cast<std::size_t>(links), st[0]) : st;
}

namespace {
// Collects the keys a visit() names.
struct KeyNames {
  std::vector<std::string>* out;
  template <class T>
  void operator()(const char* key, T&) {
    out->push_back(key);
  }
  template <class T>
  void operator()(const char* key, T&, const Domain&) {
    out->push_back(key);
  }
};
}  // namespace

const std::vector<std::string>& scenarioCriterionNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    KeyNames collect{&out};
    ScenarioCriteria c;
    c.visit(collect);
    return out;
  }();
  return names;
}

const ExpectedFailure* ScenarioConfig::expected(const std::string& row) const {
  for (const auto& e : expect) {
    if (e.row == row) return &e;
  }
  return nullptr;
}

namespace {

void checkRegressionKeys(const ScenarioConfig& c, const fs::path& file) {
  // The name is a folder name of every result: letters, digits, '_', '-', '.', not "." or "..".
  if (!isSafeFileName(c.name))
    scenarioKeyError(file, "name",
                     "'" + c.name + "' (allowed: letters, digits, '_', '-', '.'; it names result folders)");
  const int nets = !c.net.file.empty() + !c.net.sumo_home.empty() + c.net.generate.has_value();
  if (nets > 1) scenarioKeyError(file, "net", "give one of 'file', 'sumo_home' and 'generate'");
  const auto& names = scenarioCriterionNames();
  std::set<std::string> rows;
  for (std::size_t i = 0; i < c.expect.size(); ++i) {
    const ExpectedFailure& e = c.expect[i];
    const std::string key = fmt::format("expect[{}]", i);
    if (!rows.insert(e.row).second) scenarioKeyError(file, key + ".row", "'" + e.row + "' is listed twice");
    if (e.fails.empty())
      scenarioKeyError(file, key + ".fails", "empty (name the criteria the row is expected to fail)");
    for (const auto& f : e.fails) {
      if (std::find(names.begin(), names.end(), f) == names.end()) {
        scenarioKeyError(file, key + ".fails",
                         fmt::format("unknown criterion '{}' (known: {})", f, fmt::join(names, ", ")));
      }
    }
  }
  std::set<std::uint64_t> seeds;
  for (const auto s : c.seeds) {
    if (!seeds.insert(s).second) scenarioKeyError(file, "seeds", fmt::format("seed {} is listed twice", s));
  }
}
}  // namespace

ScenarioActor ParkedVehicle::actor() const {
  ScenarioActor a;
  a.id = id;
  a.type = type;
  a.edge = edge;
  a.lane = lane;
  a.position = position;
  a.stop_at = 0.0;
  a.lateral_offset = lateral_offset;
  a.heading_offset_deg = heading_offset_deg;
  return a;
}

ScenarioConfig loadScenario(const fs::path& file) {
  ScenarioConfig c = loadYamlFile<ScenarioConfig>(file);
  checkRegressionKeys(c, file);
  // The defaults that depend on random trips, filled here so the resolved scenario shows them.
  if (!c.warmup) c.warmup = c.random_trips ? kDefaultTrafficWarmup : 0.0;
  if (!c.route_traffic && c.random_trips) c.route_traffic = RouteTrafficParams{};
  if (c.route_traffic && c.route_traffic->period > 0 && !c.random_trips) {
    scenarioKeyError(file, "route_traffic", "needs random_trips (its vehicle mix and its begin and end)");
  }
  return c;
}

}  // namespace occloop
