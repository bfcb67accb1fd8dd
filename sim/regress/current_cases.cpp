#include "sim/regress/current_cases.hpp"

#include <map>
#include <set>

namespace occloop {

CaseKey caseKeyOf(const nlohmann::json& line) {
  const auto text = [&](const char* key) {
    const auto it = line.find(key);
    return it != line.end() && it->is_string() ? it->get<std::string>() : std::string();
  };
  const auto seed = line.find("seed");
  return {text("scenario"), seed != line.end() && seed->is_number() ? seed->get<std::uint64_t>() : 0, text("row")};
}

std::vector<nlohmann::json> currentCaseLines(const std::vector<nlohmann::json>& lines, const nlohmann::json* summary) {
  std::set<CaseKey> current;
  if (summary && summary->is_object() && summary->contains("case_results")) {
    for (const auto& c : (*summary)["case_results"]) current.insert(caseKeyOf(c));
  }
  std::map<CaseKey, nlohmann::json> last;
  for (const auto& j : lines) {
    if (!j.is_object() || !j.contains("status")) continue;
    if (!summary || current.count(caseKeyOf(j))) last[caseKeyOf(j)] = j;
  }
  std::vector<nlohmann::json> out;
  for (auto& [k, j] : last) out.push_back(std::move(j));
  return out;
}

}  // namespace occloop
