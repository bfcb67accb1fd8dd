#include "core/config/yaml_config.hpp"

#include "core/formats/file_io.hpp"

#include <algorithm>

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <yaml-cpp/eventhandler.h>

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

std::string Domain::describe() const {
  const auto num = [](double v) { return fmt::format("{:g}", v); };
  const bool lo_inf = std::isinf(lo), hi_inf = std::isinf(hi);
  std::string out;
  if (lo_inf && hi_inf) {
    out = "any finite number";
  } else if (hi_inf) {
    out = (lo_open ? "> " : ">= ") + num(lo);
  } else if (lo_inf) {
    out = (hi_open ? "< " : "<= ") + num(hi);
  } else if (!lo_open && !hi_open) {
    out = num(lo) + " .. " + num(hi);
  } else {
    out = (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
  }
  return ordered_pair ? "[min, max] with each " + out + " and min <= max" : out;
}

void YamlReader::domainError(const YAML::Node& node, const std::string& key, const std::string& value,
                             const std::string& allowed) const {
  throw ConfigError(yaml_detail::where(source_, node) + "key '" + key + "': " + value + ", allowed " + allowed);
}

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

void YamlReader::fileName(const char* key, std::string& value, bool is_required) {
  if (is_required) {
    required(key, value);
  } else {
    (*this)(key, value);
  }
  const YAML::Node child = std::as_const(node_)[key];
  if (!child.IsDefined() || isSafeFileName(value)) return;
  throw ConfigError(yaml_detail::where(source_, child) + "key '" + yaml_detail::joinKey(prefix_, key) + "': '" + value +
                    "' is not a file name (allowed: letters, digits, '_', '-', '.'; it names a file or folder inside "
                    "the output folder)");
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

namespace {

// One walk over the tree as its readers will see it (aliases expanded): a key given twice in one
// mapping is an error (YAML forbids it; yaml-cpp would keep the first), and so is a tree of more
// than kMaxYamlExpandedNodes nodes or deeper than kMaxYamlDepth (the walk stops there, so a "billion
// laughs" costs at most that, and a cycle ends instead of overflowing the stack).
// The bound's error names the line of the top-level key under which it was crossed (an alias's
// own mark is its anchor's).
class ExpandedTreeCheck {
 public:
  explicit ExpandedTreeCheck(const std::string& source) : source_(source) {}

  void check(const YAML::Node& node, int top_line, int depth = 0) {
    if (++visited_ > kMaxYamlExpandedNodes) {
      throw ConfigError(source_ + ":" + std::to_string(top_line) + ": the config expands to more than " +
                        std::to_string(kMaxYamlExpandedNodes) +
                        " YAML nodes once its aliases are expanded (anchors nested in anchors?); refused");
    }
    if (depth > kMaxYamlDepth) {
      throw ConfigError(source_ + ":" + std::to_string(top_line) + ": the config nests deeper than " +
                        std::to_string(kMaxYamlDepth) + " levels once its aliases are expanded (an anchor "
                        "that holds its own alias?); refused");
    }
    if (node.IsSequence()) {
      for (const auto& item : node) check(item, top_line, depth + 1);
      return;
    }
    if (!node.IsMap()) return;
    std::map<std::string, int> lines;
    for (const auto& kv : node) {
      const int line = kv.first.Mark().line + 1;
      const auto [it, fresh] =
          lines.emplace(kv.first.IsScalar() ? kv.first.Scalar() : std::string("<complex key>"), line);
      if (!fresh) {
        throw ConfigError(source_ + ":" + std::to_string(line) + ": key '" + it->first +
                          "' is given twice (first at line " + std::to_string(it->second) + ")");
      }
      check(kv.second, depth == 0 ? line : top_line, depth + 1);
    }
  }

 private:
  const std::string& source_;
  std::size_t visited_ = 0;
};

// Where documents start, for counting them with a bounded parse: yaml-cpp 0.7's LoadAll never
// ends on some malformed texts (",'" gives empty documents without end).
struct DocumentStarts : YAML::EventHandler {
  std::vector<YAML::Mark> marks;
  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

YAML::Node parseYamlText(const std::string& text, const std::string& source) {
  DocumentStarts starts;
  YAML::Node document;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    for (int k = 0; k < 2 && parser.HandleNextDocument(starts); ++k) {
    }
    document = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  if (starts.marks.size() > 1) {
    const int line = starts.marks[1].line + 1;
    throw ConfigError(source + ":" + (line > 0 ? std::to_string(line) + ": " : std::string(" ")) +
                      "a second YAML document (a config is one document; remove the '---' or split the file)");
  }
  ExpandedTreeCheck(source).check(document, document.Mark().line + 1);
  return document;
}

YAML::Node parseYamlFile(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status)) {
    throw ConfigError(path.string() + ": not a regular file (a config must be a file, not a folder, FIFO or device)");
  }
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
