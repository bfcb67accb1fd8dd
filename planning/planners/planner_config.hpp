#pragma once
// A planner configuration file:
//
//   planner: sampling          # a name from the planner registry
//   params:                    # that planner's parameters (its own strict schema)
//     normalization: {strategy: max}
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

PlannerConfig loadPlannerConfig(const std::filesystem::path& path);
PlannerConfig plannerConfigFromYaml(const YAML::Node& node, const std::string& source);
std::unique_ptr<Planner> makePlanner(const PlannerConfig& config);

}  // namespace occloop
