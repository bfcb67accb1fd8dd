#include "core/config/yaml_config.hpp"

#include <algorithm>

#include <fmt/format.h>

#include <fstream>
#include <sstream>

namespace occloop {
namespace yaml_detail {

std::string where(const std::string& source, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return source + ": ";
  return source + ":" + std::to_string(mark.line + 1) + ": ";
}

std::string describeNode(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    default:
      return "an undefined value";
  }
}

std::string joinKey(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

}  // namespace yaml_detail

void YamlReader::typeError(const YAML::Node& node, const std::string& key, std::string_view expected) const {
  throw ConfigError(yaml_detail::where(source_, node) + "key '" + key + "': expected " + std::string(expected) +
                    ", got " + yaml_detail::describeNode(node));
}

void YamlReader::oneOf(const char* key, std::string& value, std::initializer_list<std::string_view> choices) {
  oneOf(key, value, std::vector<std::string>(choices.begin(), choices.end()));
}

void YamlReader::oneOf(const char* key, std::string& value, const std::vector<std::string>& choices) {
  (*this)(key, value);
  if (std::find(choices.begin(), choices.end(), value) != choices.end()) return;
  const std::string known = fmt::format("{}", fmt::join(choices, ", "));
  const YAML::Node child = std::as_const(node_)[key];
  throw ConfigError(yaml_detail::where(source_, child.IsDefined() ? child : node_) + "key '" +
                    yaml_detail::joinKey(prefix_, key) + "': '" + value + "' is not one of: " + known);
}

void YamlReader::named(const char* key, std::string& value, std::string_view kind, const std::vector<std::string>& known) {
  (*this)(key, value);
  if (std::find(known.begin(), known.end(), value) != known.end()) return;
  const std::string names = known.empty() ? std::string("none") : fmt::format("{}", fmt::join(known, ", "));
  const YAML::Node child = std::as_const(node_)[key];
  throw ConfigError(yaml_detail::where(source_, child.IsDefined() ? child : node_) + "key '" +
                    yaml_detail::joinKey(prefix_, key) + "': unknown " + std::string(kind) + " '" + value +
                    "' (known: " + names + ")");
}

void YamlReader::finish() const {
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (seen_.count(key)) continue;
    const std::string known = fmt::format("{}", fmt::join(seen_, ", "));
    throw ConfigError(yaml_detail::where(source_, kv.first) + "unknown key '" + yaml_detail::joinKey(prefix_, key) +
                      "' (known keys" + (prefix_.empty() ? "" : " of '" + prefix_ + "'") + ": " + known + ")");
  }
}

YAML::Node parseYamlText(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
}

YAML::Node parseYamlFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string() + ": cannot open the config file (does it exist?)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parseYamlText(buffer.str(), path.string());
}

std::string emitYaml(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return std::string(out.c_str()) + "\n";
}

void saveYamlFile(const YAML::Node& node, const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << emitYaml(node);
}

}  // namespace occloop
