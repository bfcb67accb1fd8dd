#pragma once
// A planner configuration file:
//
//   planner: sampling          # a name from the planner registry
//   params:                    # that planner's parameters (its own strict schema)
//     normalization: {strategy: max}
//
// A variant of another planner file, without copying it:
//
//   base: stp3.yaml                                  # relative to this file's folder
//   set: {refiner.name: gru, costs.safety.weight: 2}  # dotted keys into the base's params
//
// Unknown top-level keys, unknown planner names and malformed params are ConfigErrors naming the
// file and line.

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <memory>
#include <string>

#include "planning/planners/planner.hpp"

namespace occloop {

struct PlannerConfig {
  std::string planner = "sampling";
  YAML::Node params;
  std::string source = "<defaults>";
};

PlannerConfig loadPlannerConfig(const std::filesystem::path& path);  // `base` files resolved
// The file's YAML with `base` resolved (what loadPlannerConfig reads): for writing variants of it.
YAML::Node loadPlannerYaml(const std::filesystem::path& path);
// What a planner file adds to a results fingerprint: its resolved YAML and, where its refiner names
// a checkpoint, that file's size and modification time (a retrained model gives other results).
// Empty when the file does not exist (the row is missing or an error elsewhere).
std::string plannerFingerprintText(const std::filesystem::path& path);
PlannerConfig plannerConfigFromYaml(const YAML::Node& node, const std::string& source);
std::unique_ptr<Planner> makePlanner(const PlannerConfig& config);

// A planner's `params` with one override applied: `key` a dotted path (e.g. `refiner.name`,
// `sampler.stp3.seed`; missing maps are created), `costs.<term>.<field>` the cost term of that
// name (`weight`, `clamp`, `params.<p>`); `value` YAML. Throws ConfigError naming `source` and the
// key when a path runs through a non-mapping or names a cost term the planner lacks.
void applyPlannerOverride(YAML::Node& params, const std::string& key, const std::string& value, const std::string& source);

}  // namespace occloop
