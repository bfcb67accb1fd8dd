#pragma once
// JSON documents read and written whole (small files: indices, CAN bus, maps). Large tables use
// the streaming reader in nuscenes/table_io instead.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

namespace occloop {

// Throws FormatError naming the path on a missing file or a syntax error.
nlohmann::json readJsonFile(const std::filesystem::path& path);
// The lines of a JSON-lines file (results.jsonl) that parse; `skipped` (if given) counts the others
// (a line cut by an interruption). Throws like readFileText on a missing file.
std::vector<nlohmann::json> readJsonLines(const std::filesystem::path& path, int* skipped = nullptr);
void writeJsonFile(const std::filesystem::path& path, const nlohmann::ordered_json& json, int indent = -1);

}  // namespace occloop
