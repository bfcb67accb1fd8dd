#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "sim/report/html.hpp"
#include "sim/report/run_pages.hpp"

namespace occloop::report {
namespace {

std::string valueWithInterval(const nlohmann::json& value, const nlohmann::json& ci, double scale, int digits) {
  const auto v = numberOf(value);
  std::string cell = v ? fmt::format("{:.{}f}", *v * scale, digits) : "–";
  if (const auto iv = intervalOf(ci)) {
    cell += fmt::format(" <span class=\"ci\">[{:.{}f}, {:.{}f}]</span>", (*iv)[0] * scale, digits, (*iv)[1] * scale, digits);
  }
  return cell;
}

std::string intervalKey(const std::string& metric) {
  const std::string base = metric.size() > 2 && metric.substr(metric.size() - 2) == "_m" ? metric.substr(0, metric.size() - 2) : metric;
  return base + "_ci";
}

// A list of scenario names as "a ×2, b".
std::string namesCounted(const nlohmann::json& names) {
  std::map<std::string, int> counts;
  for (const auto& n : names) {
    if (n.is_string()) ++counts[n.get<std::string>()];
  }
  std::string out;
  for (const auto& [n, c] : counts) out += (out.empty() ? "" : ", ") + escapeHtml(n) + (c > 1 ? fmt::format(" ×{}", c) : "");
  return out;
}

// The headline metrics first (in this order), then the rest as the summary has them.
int keyRank(const std::string& key) {
  static const std::vector<std::string> first = {"episodes", "samples", "scenarios", "cases", "passed", "failed",
                                                 "expected_failures", "errors", "score", "score_difference", "mean_score",
                                                 "epdms", "progress_ratio", "route_completion"};
  const auto it = std::find(first.begin(), first.end(), key);
  return static_cast<int>(it - first.begin());
}

}  // namespace

std::string scoreColour(double score) {
  const double s = std::clamp(score, 0.0, 1.0);
  return fmt::format("hsl({:.0f}, 70%, 78%)", 120.0 * s);
}

std::string scalarTable(const nlohmann::json& rows) {
  std::vector<std::string> keys;
  bool failed = false, versus = false;
  for (const auto& r : rows) {
    for (const auto& [k, v] : r.items()) {
      if (k == "failed" && v.is_array()) failed = true;  // a list of scenarios (a regression's is a count)
      if (k == "versus") versus = true;
      const bool ci = k.size() > 3 && k.substr(k.size() - 3) == "_ci";
      if (v.is_number() && !ci && std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
    }
  }
  std::stable_sort(keys.begin(), keys.end(), [](const std::string& a, const std::string& b) { return keyRank(a) < keyRank(b); });
  const std::string label = rows.empty() || !rows[0].is_object() || rows[0].contains("row") ? "row" : "open_metric";
  Table t;
  t.head = {escapeHtml(label)};
  if (versus) t.head.push_back("versus");
  for (const auto& k : keys) t.head.push_back(escapeHtml(k));
  if (failed) t.head.push_back("failed (scenarios)");
  for (const auto& r : rows) {
    std::vector<std::string> cells = {escapeHtml(r.value(label, ""))};
    if (versus) cells.push_back(escapeHtml(textOf(r, "versus")));
    for (const auto& k : keys) {
      const bool count = r.contains(k) && r[k].is_number_integer();
      cells.push_back(count ? std::to_string(r[k].get<long long>())
                            : valueWithInterval(r.value(k, nlohmann::json()), r.value(k + "_ci", nlohmann::json()), 1.0, 3));
    }
    if (failed) cells.push_back("<span class=\"text\">" + namesCounted(r.value("failed", nlohmann::json::array())) + "</span>");
    t.rows.push_back(std::move(cells));
  }
  return tableHtml(t);
}

std::string horizonTable(const nlohmann::json& rows, const std::vector<std::string>& metrics, double scale,
                         const std::vector<std::size_t>& horizons) {
  const char* const names[] = {"1 s", "2 s", "3 s"};
  Table t;
  t.head = {"row", "samples"};
  for (const auto& m : metrics) {
    for (std::size_t h : horizons) t.head.push_back(escapeHtml(m) + "<br>" + names[h]);
  }
  for (const auto& r : rows) {
    std::vector<std::string> cells = {escapeHtml(textOf(r, "row")), number(r.value("samples", nlohmann::json()), 0)};
    for (const auto& m : metrics) {
      const double s = m.rfind("collision", 0) == 0 ? scale : 1.0;
      const nlohmann::json v = r.value(m, nlohmann::json::array()), ci = r.value(intervalKey(m), nlohmann::json::array());
      for (std::size_t h : horizons) {
        cells.push_back(valueWithInterval(h < v.size() ? v[h] : nlohmann::json(), h < ci.size() ? ci[h] : nlohmann::json(), s,
                                          s == 1.0 ? 3 : 2));
      }
    }
    t.rows.push_back(std::move(cells));
  }
  return tableHtml(t);
}

}  // namespace occloop::report
