#pragma once
// Strict YAML -> plain struct loading (and the reverse, for config.resolved.yaml).
//
// A config struct holds its defaults and lists its fields once, in a visit function:
//
//   struct SamplerParams {
//     int num_samples = 1800;
//     std::string mode = "stp3";
//     template <class Archive> void visit(Archive& a) {
//       a("num_samples", num_samples);
//       a.oneOf("mode", mode, {"stp3", "lattice"});
//     }
//   };
//   auto params = loadYamlFile<SamplerParams>("configs/x.yaml");
//
// Every error is a ConfigError whose message starts "<file>:<line>: " and names the dotted key:
// unknown keys (with the list of known ones), wrong types, missing required keys, values outside
// a oneOf list, names that a registry does not hold (`named`, with the registry's names), names
// that would leave the output folder they name a file in (`fileName`), numbers
// outside the domain a field declares (`a("dt", dt, Domain::positive())`, core/config/domain.hpp),
// non-finite floating-point values, a key given twice in a mapping, a second YAML document.
// Supported field types: bool, integers, floating point, std::string, std::vector, std::array,
// std::map<std::string, T>, std::optional, and nested structs with a visit function.

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/config/domain.hpp"

namespace occloop {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace yaml_detail {
template <class T>
struct IsVector : std::false_type {};
template <class T, class A>
struct IsVector<std::vector<T, A>> : std::true_type {};
template <class T>
struct IsStdArray : std::false_type {};
template <class T, std::size_t N>
struct IsStdArray<std::array<T, N>> : std::true_type {};
template <class T>
struct IsMap : std::false_type {};
template <class T>
struct IsMap<std::map<std::string, T>> : std::true_type {};
template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

class NullArchive;
template <class T, class = void>
struct HasVisit : std::false_type {};
template <class T>
struct HasVisit<T, std::void_t<decltype(std::declval<T&>().visit(std::declval<NullArchive&>()))>>
    : std::true_type {};

// Only used to detect visit functions.
class NullArchive {
 public:
  template <class T>
  void operator()(const char*, T&) {}
  template <class T>
  void operator()(const char*, T&, const Domain&) {}
  template <class T>
  void required(const char*, T&) {}
  template <class T>
  void required(const char*, T&, const Domain&) {}
  void oneOf(const char*, std::string&, std::initializer_list<std::string_view>) {}
  void oneOf(const char*, std::string&, const std::vector<std::string>&) {}
  void named(const char*, std::string&, std::string_view, const std::vector<std::string>&) {}
  void fileName(const char*, std::string&, bool = false) {}
};

std::string where(const std::string& source, const YAML::Node& node);
std::string describeNode(const YAML::Node& node);
std::string joinKey(const std::string& prefix, const std::string& key);
}  // namespace yaml_detail

// Reads one mapping into a struct; constructed by readYaml, not by hand.
class YamlReader {
 public:
  YamlReader(YAML::Node node, std::string source, std::string prefix)
      : node_(std::move(node)), source_(std::move(source)), prefix_(std::move(prefix)) {}

  template <class T>
  void operator()(const char* key, T& value) {
    seen_.insert(key);
    const YAML::Node child = std::as_const(node_)[key];
    if (child.IsDefined()) parse(child, yaml_detail::joinKey(prefix_, key), value);
  }

  template <class T>
  void required(const char* key, T& value) {
    seen_.insert(key);
    const YAML::Node child = std::as_const(node_)[key];
    if (!child.IsDefined() || child.IsNull()) {
      throw ConfigError(yaml_detail::where(source_, node_) + "missing required key '" +
                        yaml_detail::joinKey(prefix_, key) + "'");
    }
    parse(child, yaml_detail::joinKey(prefix_, key), value);
  }

  // The same, the value (each element of a list) within `domain`.
  template <class T>
  void operator()(const char* key, T& value, const Domain& domain) {
    (*this)(key, value);
    const YAML::Node child = std::as_const(node_)[key];
    if (child.IsDefined()) checkDomain(child, yaml_detail::joinKey(prefix_, key), value, domain);
  }
  template <class T>
  void required(const char* key, T& value, const Domain& domain) {
    required(key, value);
    checkDomain(std::as_const(node_)[key], yaml_detail::joinKey(prefix_, key), value, domain);
  }

  void oneOf(const char* key, std::string& value, std::initializer_list<std::string_view> choices);
  void oneOf(const char* key, std::string& value, const std::vector<std::string>& choices);
  // A name from a registry of `kind` (e.g. "perception source") whose names are `known`: an unknown
  // name is an error listing them.
  void named(const char* key, std::string& value, std::string_view kind, const std::vector<std::string>& known);
  // A name that becomes a file or folder name under an output folder (a sensor channel, a
  // version): letters, digits, '_', '-', '.', never "." or ".." (core/formats/file_io.hpp).
  void fileName(const char* key, std::string& value, bool required = false);

  // Throws for keys that no visit call named.
  void finish() const;

  template <class T>
  void parse(const YAML::Node& node, const std::string& key, T& value) const;

 private:
  [[noreturn]] void typeError(const YAML::Node& node, const std::string& key, std::string_view expected) const;
  [[noreturn]] void domainError(const YAML::Node& node, const std::string& key, const std::string& value,
                                const std::string& allowed) const;
  template <class T>
  void checkDomain(const YAML::Node& node, const std::string& key, const T& value, const Domain& domain) const;

  YAML::Node node_;
  std::string source_;
  std::string prefix_;
  std::set<std::string> seen_;
};

template <class T>
void readYaml(const YAML::Node& node, const std::string& source, T& out, const std::string& prefix = "");

template <class T>
void YamlReader::parse(const YAML::Node& node, const std::string& key, T& value) const {
  using namespace yaml_detail;
  if constexpr (IsOptional<T>::value) {
    if (node.IsNull()) {
      value.reset();
    } else {
      typename T::value_type inner{};
      parse(node, key, inner);
      value = std::move(inner);
    }
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!node.IsScalar()) typeError(node, key, "true or false");
    if (!YAML::convert<bool>::decode(node, value)) typeError(node, key, "true or false");
  } else if constexpr (std::is_integral_v<T>) {
    if (!node.IsScalar()) typeError(node, key, "an integer");
    try {
      value = node.as<T>();
    } catch (const YAML::Exception&) {
      typeError(node, key, "an integer");
    }
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!node.IsScalar()) typeError(node, key, "a number");
    try {
      value = node.as<T>();
    } catch (const YAML::Exception&) {
      typeError(node, key, "a number");
    }
    if (!std::isfinite(value)) typeError(node, key, "a finite number");
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!node.IsScalar()) typeError(node, key, "a string");
    value = node.Scalar();
  } else if constexpr (IsVector<T>::value) {
    if (!node.IsSequence()) typeError(node, key, "a list");
    value.clear();
    for (std::size_t i = 0; i < node.size(); ++i) {
      value.emplace_back();  // parsed in place: defaults first, then the keys given
      parse(node[i], key + "[" + std::to_string(i) + "]", value.back());
    }
  } else if constexpr (IsStdArray<T>::value) {
    if (!node.IsSequence() || node.size() != value.size()) {
      typeError(node, key, "a list of " + std::to_string(value.size()) + " values");
    }
    for (std::size_t i = 0; i < value.size(); ++i) parse(node[i], key + "[" + std::to_string(i) + "]", value[i]);
  } else if constexpr (IsMap<T>::value) {
    if (!node.IsMap()) typeError(node, key, "a mapping");
    value.clear();
    for (const auto& kv : node) {
      typename T::mapped_type item{};
      const std::string name = kv.first.Scalar();
      parse(kv.second, joinKey(key, name), item);
      value.emplace(name, std::move(item));
    }
  } else if constexpr (HasVisit<T>::value) {
    if (!node.IsMap()) typeError(node, key, "a mapping");
    readYaml(node, source_, value, key);
  } else {
    static_assert(sizeof(T) == 0, "unsupported config field type");
  }
}

template <class T>
void YamlReader::checkDomain(const YAML::Node& node, const std::string& key, const T& value, const Domain& domain) const {
  using namespace yaml_detail;
  if constexpr (IsOptional<T>::value) {
    if (value) checkDomain(node, key, *value, domain);
  } else if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
    if (!domain.contains(static_cast<double>(value))) domainError(node, key, node.Scalar(), domain.describe());
  } else if constexpr (IsVector<T>::value || IsStdArray<T>::value) {
    for (std::size_t i = 0; i < value.size(); ++i) checkDomain(node[i], key + "[" + std::to_string(i) + "]", value[i], domain);
    if constexpr (std::is_arithmetic_v<typename T::value_type>) {
      if (domain.ordered_pair && value.size() == 2 && value[0] > value[1]) {
        domainError(node, key, "[" + node[0].Scalar() + ", " + node[1].Scalar() + "]", "[min, max] with min <= max");
      }
    }
  } else if constexpr (IsMap<T>::value) {
    for (const auto& [name, item] : value) checkDomain(node[name], joinKey(key, name), item, domain);
  } else {
    static_assert(sizeof(T) == 0, "a domain applies to numbers and lists of them");
  }
}

template <class T>
void readYaml(const YAML::Node& node, const std::string& source, T& out, const std::string& prefix) {
  if (node.IsNull()) return;  // an empty document keeps the defaults
  if (!node.IsMap()) {
    throw ConfigError(yaml_detail::where(source, node) + "expected a mapping" +
                      (prefix.empty() ? std::string() : " for '" + prefix + "'") + ", got " +
                      yaml_detail::describeNode(node));
  }
  YamlReader reader(node, source, prefix);
  out.visit(reader);
  reader.finish();
}

// The most nodes a config may hold once its aliases are expanded (an alias is a reference to its
// anchor's node, so ten anchors of ten aliases each are 10^10 nodes to every walk of the tree).
// The shipped configs hold a few thousand; a config over the bound is refused while it is read.
inline constexpr std::size_t kMaxYamlExpandedNodes = 1'000'000;
// The deepest a config may nest (mappings and lists in each other, aliases expanded): the shipped
// ones nest under 10; an anchor that holds its own alias (`&a [*a]`) nests without end.
inline constexpr int kMaxYamlDepth = 200;

// Parses a YAML document (syntax errors carry the line too). Refuses a second document, a key
// given twice, and a tree of more than kMaxYamlExpandedNodes nodes or deeper than kMaxYamlDepth
// after alias expansion.
YAML::Node parseYamlText(const std::string& text, const std::string& source);
YAML::Node parseYamlFile(const std::filesystem::path& path);

template <class T>
T loadYamlString(const std::string& text, const std::string& source = "<string>") {
  T out{};
  readYaml(parseYamlText(text, source), source, out);
  return out;
}

template <class T>
T loadYamlFile(const std::filesystem::path& path) {
  T out{};
  readYaml(parseYamlFile(path), path.string(), out);
  return out;
}

// Builds the YAML of a struct with every field, defaults included.
class YamlWriter {
 public:
  template <class T>
  void operator()(const char* key, T& value) {
    node_[key] = encode(value);
  }
  template <class T>
  void operator()(const char* key, T& value, const Domain&) {
    node_[key] = encode(value);
  }
  template <class T>
  void required(const char* key, T& value) {
    node_[key] = encode(value);
  }
  template <class T>
  void required(const char* key, T& value, const Domain&) {
    node_[key] = encode(value);
  }
  void oneOf(const char* key, std::string& value, std::initializer_list<std::string_view>) { node_[key] = value; }
  void oneOf(const char* key, std::string& value, const std::vector<std::string>&) { node_[key] = value; }
  void named(const char* key, std::string& value, std::string_view, const std::vector<std::string>&) { node_[key] = value; }
  void fileName(const char* key, std::string& value, bool = false) { node_[key] = value; }
  const YAML::Node& node() const { return node_; }

  template <class T>
  static YAML::Node encode(const T& value) {
    using namespace yaml_detail;
    if constexpr (IsOptional<T>::value) {
      return value ? encode(*value) : YAML::Node(YAML::NodeType::Null);
    } else if constexpr (std::is_arithmetic_v<T> || std::is_same_v<T, std::string>) {
      return YAML::Node(value);
    } else if constexpr (IsVector<T>::value || IsStdArray<T>::value) {
      YAML::Node seq(YAML::NodeType::Sequence);
      for (const auto& item : value) seq.push_back(encode(item));
      return seq;
    } else if constexpr (IsMap<T>::value) {
      YAML::Node map(YAML::NodeType::Map);
      for (const auto& [k, v] : value) map[k] = encode(v);
      return map;
    } else if constexpr (HasVisit<T>::value) {
      YamlWriter writer;
      writer.node_ = YAML::Node(YAML::NodeType::Map);
      T copy = value;
      copy.visit(writer);
      return writer.node_;
    } else {
      static_assert(sizeof(T) == 0, "unsupported config field type");
    }
  }

 private:
  YAML::Node node_{YAML::NodeType::Map};
};

template <class T>
YAML::Node toYaml(const T& value) {
  return YamlWriter::encode(value);
}

std::string emitYaml(const YAML::Node& node);
void saveYamlFile(const YAML::Node& node, const std::filesystem::path& path);

}  // namespace occloop
