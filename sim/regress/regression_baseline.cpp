#include "sim/regress/regression_baseline.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <fstream>
#include <map>
#include <set>
#include <tuple>

#include "core/formats/file_io.hpp"
#include "core/formats/json_io.hpp"
#include "sim/regress/current_cases.hpp"

namespace occloop {
namespace {

CaseKey keyOf(const nlohmann::json& l) { return caseKeyOf(l); }
std::string nameOf(const CaseKey& k) { return fmt::format("{} seed {} / {}", std::get<0>(k), std::get<1>(k), std::get<2>(k)); }

}  // namespace

double regressMetric(const nlohmann::json& l, const char* key) {
  return l.contains("metrics") && l["metrics"].contains(key) && l["metrics"][key].is_number() ? l["metrics"][key].get<double>() : 0.0;
}

namespace {

double metric(const nlohmann::json& l, const char* key) { return regressMetric(l, key); }

bool passing(const std::string& status) { return status == "pass" || status == "xfail" || status == "xpass"; }
std::string statusText(const nlohmann::json& l) {
  const auto failed = l.value("failed", std::vector<std::string>{});
  const std::string status = l.value("status", "error");
  return failed.empty() ? status : fmt::format("{} ({})", status, fmt::join(failed, ", "));
}

std::map<CaseKey, nlohmann::json> byCase(const std::vector<nlohmann::json>& lines) {
  std::map<CaseKey, nlohmann::json> out;
  for (const auto& l : lines) out[keyOf(l)] = l;
  return out;
}

// What got worse (first) and better (second) from `before` to `now` for one case.
std::pair<std::vector<std::string>, std::vector<std::string>> changes(const nlohmann::json& now, const nlohmann::json& before,
                                                                      const RegressTolerances& tol) {
  std::vector<std::string> worse, better;
  const std::string s0 = before.value("status", "error"), s1 = now.value("status", "error");
  if (passing(s0) && !passing(s1)) worse.push_back(statusText(before) + " -> " + statusText(now));
  if (!passing(s0) && passing(s1)) better.push_back(statusText(before) + " -> " + statusText(now));
  const double c0 = metric(before, "collisions_at_fault"), c1 = metric(now, "collisions_at_fault");
  if (tol.new_collision && c0 == 0 && c1 > 0) worse.push_back("a new at-fault collision");
  if (c0 > 0 && c1 == 0) better.push_back("no at-fault collision any more");
  const auto compare = [&](const char* key, double drop, const char* label) {
    const double a = metric(before, key), b = metric(now, key);
    if (a - b > drop) worse.push_back(fmt::format("{} {:.2f} -> {:.2f}", label, a, b));
    if (b - a > drop) better.push_back(fmt::format("{} {:.2f} -> {:.2f}", label, a, b));
  };
  if (s1 != "error" && s0 != "error") {
    compare("score", tol.score_drop, "score");
    compare("route_completion", tol.route_completion_drop, "route completion");
  }
  return {worse, better};
}

std::string changeList(const std::vector<CaseChange>& changes) {
  std::string md;
  for (const auto& c : changes) md += fmt::format("- {} seed {} / {}: {}\n", c.scenario, c.seed, c.row, fmt::join(c.what, "; "));
  return md.empty() ? "none\n" : md;
}

}  // namespace

BaselineComparison compareWithBaseline(const std::vector<nlohmann::json>& now, const std::vector<nlohmann::json>& before,
                                       const RegressTolerances& tol) {
  BaselineComparison out;
  const auto a = byCase(now), b = byCase(before);
  for (const auto& [key, line] : a) {
    const auto it = b.find(key);
    if (it == b.end()) {
      out.only_now.push_back(nameOf(key));
      continue;
    }
    auto [worse, better] = changes(line, it->second, tol);
    const auto& [scenario, seed, row] = key;
    if (!worse.empty()) out.regressions.push_back({scenario, row, seed, worse});
    if (!better.empty()) out.improvements.push_back({scenario, row, seed, better});
  }
  for (const auto& [key, line] : b) {
    if (!a.count(key)) out.only_before.push_back(nameOf(key));
  }
  return out;
}

std::string BaselineComparison::markdown() const {
  std::string md = fmt::format("## Against the baseline\n\n{} regressions, {} improvements.\n\n### Regressions\n\n{}\n### Improvements\n\n{}",
                               regressions.size(), improvements.size(), changeList(regressions), changeList(improvements));
  if (!only_now.empty()) md += fmt::format("\nNot in the baseline: {}\n", fmt::join(only_now, ", "));
  if (!only_before.empty()) md += fmt::format("\nOnly in the baseline: {}\n", fmt::join(only_before, ", "));
  return md;
}

nlohmann::ordered_json BaselineComparison::json() const {
  const auto list = [](const std::vector<CaseChange>& cs) {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (const auto& c : cs) j.push_back({{"scenario", c.scenario}, {"seed", c.seed}, {"row", c.row}, {"what", c.what}});
    return j;
  };
  return {{"regressions", list(regressions)}, {"improvements", list(improvements)}, {"only_now", only_now},
          {"only_before", only_before}};
}

std::vector<nlohmann::json> regressionLines(const std::filesystem::path& dir) {
  const auto file = dir / "results.jsonl";
  requireRegularFileIfPresent(file);
  if (!std::filesystem::is_regular_file(file)) throw std::runtime_error("regress: no results.jsonl in " + dir.string());
  // Only the cases of the folder's last run (its summary.json) where it has one.
  const bool has_summary = std::filesystem::is_regular_file(dir / "summary.json");
  nlohmann::json summary;
  if (has_summary) {
    std::ifstream s(dir / "summary.json");
    summary = nlohmann::json::parse(s, nullptr, false);
  }
  return currentCaseLines(readJsonLines(file), has_summary ? &summary : nullptr);
}

}  // namespace occloop
