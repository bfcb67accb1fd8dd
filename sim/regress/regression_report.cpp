#include "sim/regress/regression_report.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <pugixml.hpp>
#include <set>
#include <sstream>

#include "core/formats/file_io.hpp"
#include "core/formats/json_io.hpp"
#include "sim/regress/regression_baseline.hpp"

namespace occloop {
namespace {

std::string statusOf(const nlohmann::json& l) { return l.value("status", "error"); }
double scoreOf(const nlohmann::json& l) { return regressMetric(l, "score"); }
bool atFault(const nlohmann::json& l) { return regressMetric(l, "collisions_at_fault") > 0; }

void count(RegressReport& r, const std::string& status) {
  ++r.cases;
  if (status == "pass") ++r.passed;
  else if (status == "fail") ++r.failed;
  else if (status == "xfail") ++r.expected_failures;
  else if (status == "xpass") ++r.unexpected_passes;
  else ++r.errors;
}

// The lines in a fixed order (scenario, seed, row), whatever order they finished in.
std::vector<nlohmann::json> sorted(std::vector<nlohmann::json> lines) {
  std::sort(lines.begin(), lines.end(), [](const auto& a, const auto& b) {
    return std::make_tuple(a.value("scenario", ""), a.value("seed", 0ULL), a.value("row", "")) <
           std::make_tuple(b.value("scenario", ""), b.value("seed", 0ULL), b.value("row", ""));
  });
  return lines;
}

// A row's lines grouped by scenario (seeds in order).
std::map<std::string, std::vector<nlohmann::json>> byScenario(const std::vector<nlohmann::json>& lines, const std::string& row) {
  std::map<std::string, std::vector<nlohmann::json>> out;
  for (const auto& l : lines) {
    if (l.value("row", "") == row) out[l.value("scenario", "")].push_back(l);
  }
  return out;
}

// The share of steps with an actor near the ego over a scenario's cases: the mean and the least.
std::pair<double, double> actorShare(const std::vector<nlohmann::json>& ls) {
  double mean = 0, least = 1;
  for (const auto& l : ls) {
    mean += regressMetric(l, "actor_share") / double(ls.size());
    least = std::min(least, regressMetric(l, "actor_share"));
  }
  return {mean, ls.empty() ? 0.0 : least};
}

nlohmann::ordered_json countsJson(const RegressReport& r) {
  return {{"cases", r.cases}, {"passed", r.passed}, {"failed", r.failed}, {"expected_failures", r.expected_failures},
          {"unexpected_passes", r.unexpected_passes}, {"errors", r.errors}};
}

nlohmann::ordered_json rowJson(const std::vector<nlohmann::json>& lines, const std::string& row) {
  RegressReport r;
  double score = 0;
  int at_fault = 0;
  nlohmann::ordered_json scenarios = nlohmann::ordered_json::object();
  for (const auto& [name, ls] : byScenario(lines, row)) {
    std::vector<double> scores;
    std::vector<std::string> statuses;
    for (const auto& l : ls) {
      count(r, statusOf(l));
      scores.push_back(scoreOf(l));
      statuses.push_back(statusOf(l));
      score += scoreOf(l);
      at_fault += atFault(l) ? 1 : 0;
    }
    double mean = 0;
    for (double s : scores) mean += s / scores.size();
    scenarios[name] = {{"seeds", ls.size()}, {"statuses", statuses}, {"score_mean", mean},
                       {"score_min", *std::min_element(scores.begin(), scores.end())},
                       {"score_max", *std::max_element(scores.begin(), scores.end())},
                       {"actor_share_mean", actorShare(ls).first}};
  }
  nlohmann::ordered_json j = {{"row", row}};
  j.update(countsJson(r));
  j["mean_score"] = r.cases ? score / r.cases : 0.0;
  j["at_fault_collision_cases"] = at_fault;
  j["scenarios"] = scenarios;
  return j;
}

// One summary cell: the status (counted over seeds) and the score (its range over seeds).
std::string cell(const std::vector<nlohmann::json>& ls) {
  std::map<std::string, int> statuses;
  double lo = 1e9, hi = -1e9, mean = 0;
  for (const auto& l : ls) {
    ++statuses[statusOf(l)];
    lo = std::min(lo, scoreOf(l));
    hi = std::max(hi, scoreOf(l));
    mean += scoreOf(l) / ls.size();
  }
  std::vector<std::string> parts;
  for (const auto& [s, n] : statuses) {
    const std::string name = s == "fail" || s == "error" ? "**" + s + "**" : s;
    parts.push_back(ls.size() > 1 ? fmt::format("{} x{}", name, n) : name);
  }
  const std::string score = ls.size() > 1 ? fmt::format("{:.2f} [{:.2f}, {:.2f}]", mean, lo, hi) : fmt::format("{:.2f}", mean);
  return fmt::format("{} {}", fmt::join(parts, ", "), score);
}

// A case's message on one line: its first line and, where the message goes on (an error's log
// tail), the last non-empty line of the rest (the child's own error, as a rule).
std::string oneLine(const std::string& message) {
  const std::size_t nl = message.find('\n');
  if (nl == std::string::npos) return message;
  std::string last;
  std::istringstream rest(message.substr(nl + 1));
  for (std::string l; std::getline(rest, l);) {
    if (l.find_first_not_of(" \t\r") != std::string::npos) last = l;
  }
  return message.substr(0, nl) + (last.empty() ? "" : " " + last);
}

std::string failuresMarkdown(const std::vector<nlohmann::json>& lines) {
  std::string md;
  for (const auto& l : lines) {
    const std::string s = statusOf(l);
    if (s != "fail" && s != "error" && s != "xpass") continue;
    const std::string what = s == "error" ? l.value("message", "") : s == "xpass" ? "an expected failure did not happen"
                                                                                  : fmt::format("{}", fmt::join(l.value("failed", std::vector<std::string>{}), ", "));
    md += fmt::format("- {} seed {} / {}: {}: {} (log: {})\n", l.value("scenario", ""), l.value("seed", 0ULL), l.value("row", ""),
                      s, oneLine(what), l.value("log", ""));
  }
  return md.empty() ? "" : "\n## Failures, errors and unexpected passes\n\n" + md;
}

}  // namespace

RegressReport regressCounts(const std::vector<nlohmann::json>& lines) {
  RegressReport r;
  for (const auto& l : lines) count(r, statusOf(l));
  return r;
}

std::vector<ScorePairedDifference> regressPairedDifferences(const std::vector<nlohmann::json>& lines,
                                                            const std::vector<std::string>& rows,
                                                            const RegressPairing& pairing) {
  std::vector<nlohmann::json> episodes;  // as the closed loop's episode lines
  std::set<std::string> wanted;
  for (const auto& l : lines) {
    if (statusOf(l) == "error") continue;
    episodes.push_back({{"row", l.value("row", "")}, {"episode", l.value("case", "")}, {"scenario", l.value("scenario", "")},
                        {"score", scoreOf(l)}});
    wanted.insert(l.value("case", ""));
  }
  return pairedDifferences(episodes, reportedPairs(pairing.pairs, rows), wanted, pairing.bootstrap, pairing.seed);
}

RegressPairing pairingOfSummary(const nlohmann::json& summary) {
  RegressPairing p;
  if (!summary.contains("pairing") || !summary["pairing"].is_object()) return p;
  const nlohmann::json& j = summary["pairing"];
  p.bootstrap = j.value("bootstrap", p.bootstrap);
  p.seed = j.value("seed", p.seed);
  for (const auto& pair : j.value("pairs", nlohmann::json::array())) {
    p.pairs.push_back({pair.value("row", ""), pair.value("versus", "")});
  }
  return p;
}

namespace {

nlohmann::ordered_json pairedJson(const std::vector<nlohmann::json>& lines, const std::vector<std::string>& rows,
                                  const RegressPairing& pairing) {
  nlohmann::ordered_json paired = nlohmann::ordered_json::array();
  for (const auto& p : regressPairedDifferences(lines, rows, pairing)) {
    paired.push_back({{"row", p.row}, {"versus", p.versus}, {"scenarios", p.scenarios},
                      {"score_difference", p.score.mean}, {"score_difference_ci", p.score.ci}});
  }
  return paired;
}

nlohmann::ordered_json pairingJson(const RegressPairing& pairing) {
  nlohmann::ordered_json pairs = nlohmann::ordered_json::array();
  for (const auto& p : pairing.pairs) pairs.push_back({{"row", p.row}, {"versus", p.versus}});
  return {{"pairs", pairs}, {"bootstrap", pairing.bootstrap}, {"seed", pairing.seed}};
}

}  // namespace

nlohmann::ordered_json regressSummaryJson(const std::vector<nlohmann::json>& unsorted, const std::vector<std::string>& rows,
                                          const RegressPairing& pairing) {
  const auto lines = sorted(unsorted);
  nlohmann::ordered_json j = countsJson(regressCounts(lines));
  j["rows"] = nlohmann::ordered_json::array();
  for (const auto& row : rows) j["rows"].push_back(rowJson(lines, row));
  j["paired"] = pairedJson(lines, rows, pairing);
  j["pairing"] = pairingJson(pairing);
  j["case_results"] = nlohmann::ordered_json::array();
  for (const auto& l : lines) {
    j["case_results"].push_back({{"scenario", l.value("scenario", "")}, {"seed", l.value("seed", 0ULL)}, {"row", l.value("row", "")},
                                 {"status", statusOf(l)}, {"failed", l.value("failed", std::vector<std::string>{})},
                                 {"score", scoreOf(l)}});
  }
  return j;
}

std::string regressSummaryMarkdown(const std::vector<nlohmann::json>& unsorted, const std::vector<std::string>& rows,
                                   const RegressPairing& pairing) {
  const auto lines = sorted(unsorted);
  std::string md = "# Regression\n\n| row | cases | pass | fail | expected fail | unexpected pass | error | mean score | "
                   "cases with an at-fault collision |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& row : rows) {
    const auto j = rowJson(lines, row);
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {:.3f} | {} |\n", row, j["cases"].get<int>(), j["passed"].get<int>(),
                      j["failed"].get<int>(), j["expected_failures"].get<int>(), j["unexpected_passes"].get<int>(),
                      j["errors"].get<int>(), j["mean_score"].get<double>(), j["at_fault_collision_cases"].get<int>());
  }
  if (const auto paired = regressPairedDifferences(lines, rows, pairing); !paired.empty()) {
    md += '\n';
    md += pairedMarkdown(paired);
  }
  std::map<std::string, std::string> tags;
  std::map<std::string, std::vector<nlohmann::json>> cases;
  for (const auto& l : lines) {
    tags[l.value("scenario", "")] = fmt::format("{}", fmt::join(l.value("tags", std::vector<std::string>{}), ", "));
    cases[l.value("scenario", "")].push_back(l);
  }
  md += "\n## Scenario x row\n\nStatus (over the scenario's seeds) and score (mean [min, max] over seeds). Traffic "
        "near: the share of steps with an actor within the scoring's `actor_near_m` of the ego, mean [least] over the "
        "scenario's cases.\n\n| scenario | tags | traffic near |";
  for (const auto& row : rows) md += " " + row + " |";
  md += "\n|---|---|---|";
  for (std::size_t i = 0; i < rows.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& [scenario, t] : tags) {
    const auto [share, least] = actorShare(cases[scenario]);
    md += fmt::format("| {} | {} | {:.2f} [{:.2f}] |", scenario, t, share, least);
    for (const auto& row : rows) {
      const auto ls = byScenario(lines, row);
      const auto it = ls.find(scenario);
      md += fmt::format(" {} |", it == ls.end() ? std::string("-") : cell(it->second));
    }
    md += "\n";
  }
  return md + failuresMarkdown(lines);
}

std::string junitXml(const std::vector<nlohmann::json>& unsorted, const std::vector<std::string>& rows) {
  const auto lines = sorted(unsorted);
  pugi::xml_document doc;
  pugi::xml_node suites = doc.append_child("testsuites");
  const RegressReport all = regressCounts(lines);
  suites.append_attribute("name") = "occloop regress";
  suites.append_attribute("tests") = all.cases;
  suites.append_attribute("failures") = all.failed;
  suites.append_attribute("errors") = all.errors;
  suites.append_attribute("skipped") = all.expected_failures;
  for (const auto& row : rows) {
    std::vector<nlohmann::json> mine;
    for (const auto& l : lines) {
      if (l.value("row", "") == row) mine.push_back(l);
    }
    const RegressReport r = regressCounts(mine);
    pugi::xml_node suite = suites.append_child("testsuite");
    suite.append_attribute("name") = row.c_str();
    suite.append_attribute("tests") = r.cases;
    suite.append_attribute("failures") = r.failed;
    suite.append_attribute("errors") = r.errors;
    suite.append_attribute("skipped") = r.expected_failures;
    for (const auto& l : mine) {
      pugi::xml_node tc = suite.append_child("testcase");
      tc.append_attribute("classname") = ("regress." + fileSafeName(row)).c_str();
      tc.append_attribute("name") = fmt::format("{} seed {}", l.value("scenario", ""), l.value("seed", 0ULL)).c_str();
      tc.append_attribute("time") = fmt::format("{:.1f}", l.value("wall_s", 0.0)).c_str();
      const std::string s = statusOf(l);
      const std::string failed = fmt::format("{}", fmt::join(l.value("failed", std::vector<std::string>{}), ", "));
      if (s == "fail") {
        pugi::xml_node f = tc.append_child("failure");
        f.append_attribute("type") = "criteria";
        f.append_attribute("message") = ("failed criteria: " + failed).c_str();
        f.text() = fmt::format("score {:.3f}; log: {}", scoreOf(l), l.value("log", "")).c_str();
      } else if (s == "error") {
        pugi::xml_node e = tc.append_child("error");
        e.append_attribute("type") = "run";
        const std::string message = l.value("message", "");
        e.append_attribute("message") = message.substr(0, message.find('\n')).c_str();
        e.text() = (message + "\nlog: " + l.value("log", "")).c_str();
      } else if (s == "xfail") {
        const std::string reason = l.contains("expected") ? l["expected"].value("reason", "") : "";
        tc.append_child("skipped").append_attribute("message") =
            ("expected failure (" + failed + ")" + (reason.empty() ? "" : ": " + reason)).c_str();
      } else if (s == "xpass") {
        tc.append_child("system-out").text() = "an expected failure did not happen: the scenario's expect entry may be stale";
      }
    }
  }
  std::ostringstream out;
  doc.save(out, "  ", pugi::format_default, pugi::encoding_utf8);
  return out.str();
}

RegressReport writeRegressReport(const std::vector<nlohmann::json>& lines, const std::vector<std::string>& rows,
                                 const std::filesystem::path& out, const RegressPairing& pairing) {
  writeJsonFile(out / "summary.json", regressSummaryJson(lines, rows, pairing), 1);
  writeFileAtomically(out / "summary.md", regressSummaryMarkdown(lines, rows, pairing));
  writeFileAtomically(out / "junit.xml", junitXml(lines, rows));
  return regressCounts(lines);
}

}  // namespace occloop
