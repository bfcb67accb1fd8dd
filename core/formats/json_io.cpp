#include "core/formats/json_io.hpp"

#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/formats/file_io.hpp"
#include "core/formats/npy.hpp"  // FormatError

namespace occloop {

nlohmann::json readJsonFile(const std::filesystem::path& path) {
  const std::string text = readFileText(path);
  // A key twice in one object is an error (the parser would keep one of the values).
  std::vector<std::set<std::string>> keys;
  std::string duplicate;
  const nlohmann::json::parser_callback_t check = [&](int, nlohmann::json::parse_event_t event, nlohmann::json& value) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::object_start) keys.emplace_back();
    if (event == Event::object_end && !keys.empty()) keys.pop_back();
    if (event == Event::key && !keys.empty() && !keys.back().insert(value.get<std::string>()).second && duplicate.empty()) {
      duplicate = value.get<std::string>();
    }
    return true;
  };
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text, check);
  } catch (const nlohmann::json::exception& e) {  // syntax, and numbers out of range
    throw FormatError(path.string() + ": not valid JSON: " + e.what());
  }
  if (!duplicate.empty()) throw FormatError(path.string() + ": key '" + duplicate + "' appears twice in one object");
  return json;
}

std::vector<nlohmann::json> readJsonLines(const std::filesystem::path& path, int* skipped) {
  std::vector<nlohmann::json> out;
  std::istringstream text(readFileText(path));
  for (std::string line; std::getline(text, line);) {
    if (line.empty()) continue;
    nlohmann::json j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (!j.is_discarded()) {
      out.push_back(std::move(j));
    } else if (skipped) {
      ++*skipped;
    }
  }
  return out;
}

void writeJsonFile(const std::filesystem::path& path, const nlohmann::ordered_json& json, int indent) {
  writeFileAtomically(path, json.dump(indent) + "\n");
}

}  // namespace occloop
