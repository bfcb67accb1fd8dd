#include "core/formats/json_io.hpp"

#include "core/formats/file_io.hpp"
#include "core/formats/npy.hpp"  // FormatError

namespace occloop {

nlohmann::json readJsonFile(const std::filesystem::path& path) {
  const std::string text = readFileText(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw FormatError(path.string() + ": not valid JSON: " + e.what());
  }
}

void writeJsonFile(const std::filesystem::path& path, const nlohmann::ordered_json& json, int indent) {
  writeFileAtomically(path, json.dump(indent) + "\n");
}

}  // namespace occloop
