#include "planning/planners/planner_config.hpp"

#include "core/config/yaml_config.hpp"

namespace occloop {
namespace {

std::vector<std::string> splitDots(const std::string& key) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : key) {
    if (c == '.') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  parts.push_back(cur);
  return parts;
}

constexpr int kMaxBaseDepth = 8;  // base files naming base files: a cycle stops here

// The file's YAML with its `base` (a planner file, relative to this one's folder) resolved and
// its `set` overrides applied to the base's params.
YAML::Node resolvedPlannerYaml(const std::filesystem::path& path, int depth) {
  const YAML::Node node = parseYamlFile(path);
  if (!node.IsMap() || !node["base"]) return node;
  if (depth >= kMaxBaseDepth) throw ConfigError(path.string() + ": `base` files nest too deep (a cycle?)");
  std::filesystem::path base_path;
  for (const auto& kv : node) {
    const std::string key = kv.first.Scalar();
    if (key == "base") {
      if (!kv.second.IsScalar()) throw ConfigError(yaml_detail::where(path.string(), kv.second) + "key 'base': expected a file");
      base_path = kv.second.Scalar();
    } else if (key != "set") {
      throw ConfigError(yaml_detail::where(path.string(), kv.first) + "unknown key '" + key + "' beside 'base' (known keys: base, set)");
    }
  }
  if (base_path.is_relative()) base_path = path.parent_path() / base_path;
  YAML::Node resolved = YAML::Clone(resolvedPlannerYaml(base_path, depth + 1));
  if (const YAML::Node set = node["set"]) {
    if (!set.IsMap()) throw ConfigError(yaml_detail::where(path.string(), set) + "key 'set': expected a mapping of dotted keys");
    if (!resolved["params"]) resolved["params"] = YAML::Node(YAML::NodeType::Map);
    YAML::Node params = resolved["params"];
    for (const auto& kv : set) applyPlannerOverride(params, kv.first.Scalar(), YAML::Dump(kv.second), path.string());
  }
  return resolved;
}

}  // namespace

void applyPlannerOverride(YAML::Node& params, const std::string& key, const std::string& value, const std::string& source) {
  // yaml-cpp's Node assignment writes through to the node assigned to; reset() rebinds instead.
  const std::vector<std::string> parts = splitDots(key);
  YAML::Node node;
  node.reset(params);
  std::size_t i = 0;
  if (parts.size() >= 3 && parts[0] == "costs") {
    // costs.<term>.<field...>: the list entry whose name is <term>.
    YAML::Node costs = params["costs"];
    YAML::Node found;
    bool have = false;
    if (costs && costs.IsSequence()) {
      for (std::size_t k = 0; k < costs.size(); ++k) {
        YAML::Node entry = costs[k];
        if (entry["name"] && entry["name"].as<std::string>() == parts[1]) {
          found.reset(entry);
          have = true;
        }
      }
    }
    if (!have) throw ConfigError(source + ": override key '" + key + "': the planner has no cost term '" + parts[1] + "'");
    node.reset(found);
    i = 2;
  }
  for (; i + 1 < parts.size(); ++i) {
    if (!node.IsMap() && node.IsDefined() && !node.IsNull()) {
      throw ConfigError(source + ": override key '" + key + "': '" + parts[i - 1] + "' is not a mapping");
    }
    if (!node[parts[i]]) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
    YAML::Node next = node[parts[i]];
    node.reset(next);
  }
  node[parts.back()] = parseYamlText(value, source + ": override '" + key + "'");
}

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

YAML::Node loadPlannerYaml(const std::filesystem::path& path) { return resolvedPlannerYaml(path, 0); }

std::string plannerFingerprintText(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) return "";
  const YAML::Node node = loadPlannerYaml(path);
  std::string text = emitYaml(node);
  for (const char* part : {"refiner", "cost_volume"}) {  // the parts that read a trained model
    const YAML::Node params = node["params"];
    const YAML::Node checkpoint = params && params[part] ? params[part]["checkpoint"] : YAML::Node();
    if (checkpoint && checkpoint.IsScalar() && std::filesystem::is_regular_file(checkpoint.Scalar())) {
      const std::filesystem::path c = checkpoint.Scalar();
      const std::string label = std::string(part) == "refiner" ? "checkpoint " : std::string(part) + " checkpoint ";
      text += "\n" + label + std::to_string(std::filesystem::file_size(c)) + " " +
              std::to_string(std::filesystem::last_write_time(c).time_since_epoch().count());
    }
  }
  return text;
}

PlannerConfig loadPlannerConfig(const std::filesystem::path& path) {
  return plannerConfigFromYaml(resolvedPlannerYaml(path, 0), path.string());
}

std::unique_ptr<Planner> makePlanner(const PlannerConfig& config) {
  return makePlanner(config.planner, config.params, config.source);
}

}  // namespace occloop
