#pragma once
// A regression folder's cases as its last run left them: results.jsonl keeps the lines of other
// filters, shards, edits and reruns, summary.json's case_results names the last run's cases. Used
// by the baseline comparison and the results browser (so it needs core only).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>
#include <vector>

namespace occloop {

using CaseKey = std::tuple<std::string, std::uint64_t, std::string>;  // scenario, seed, row
CaseKey caseKeyOf(const nlohmann::json& line);

// The lines with a status, the last one of each case, in case order; with `summary`, only the
// cases of its case_results (none where it has none).
std::vector<nlohmann::json> currentCaseLines(const std::vector<nlohmann::json>& lines, const nlohmann::json* summary);

}  // namespace occloop
