#include "planning/planners/planner_config.hpp"

#include "core/config/yaml_config.hpp"

namespace occloop {

PlannerConfig plannerConfigFromYaml(const YAML::Node& node, const std::string& source) {
  PlannerConfig c;
  c.source = source;
  if (!node || node.IsNull()) return c;
  if (!node.IsMap()) throw ConfigError(yaml_detail::where(source, node) + "expected a mapping with 'planner' and 'params'");
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    if (key == "planner") {
      if (!kv.second.IsScalar()) throw ConfigError(yaml_detail::where(source, kv.second) + "key 'planner': expected a name");
      c.planner = kv.second.Scalar();
    } else if (key == "params") {
      c.params = kv.second;
    } else {
      throw ConfigError(yaml_detail::where(source, kv.first) + "unknown key '" + key + "' (known keys: planner, params)");
    }
  }
  registerBuiltinPlanners();
  if (!plannerRegistry().contains(c.planner)) {
    try {
      plannerRegistry().get(c.planner);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(yaml_detail::where(source, node["planner"]) + e.what());
    }
  }
  return c;
}

PlannerConfig loadPlannerConfig(const std::filesystem::path& path) {
  return plannerConfigFromYaml(parseYamlFile(path), path.string());
}

std::unique_ptr<Planner> makePlanner(const PlannerConfig& config) {
  return makePlanner(config.planner, config.params, config.source);
}

}  // namespace occloop
