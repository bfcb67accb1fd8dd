// The sweep's run page: every variant x row with its metrics, a chart per metric, and links to the
// variants' own run pages (each an open- or closed-loop run inside the sweep's folder).

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "sim/report/html.hpp"
#include "sim/report/run_pages.hpp"

namespace occloop::report {
namespace fs = std::filesystem;
namespace {

std::vector<std::string> metricNames(const nlohmann::json& entries) {
  std::vector<std::string> out;
  for (const auto& e : entries) {
    for (const auto& [k, v] : e.items()) {
      if (v.is_number() && k != "samples" && k != "episodes" && std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
    }
  }
  return out;
}

std::vector<std::string> firstSeen(const nlohmann::json& entries, const char* key) {
  std::vector<std::string> out;
  for (const auto& e : entries) {
    const std::string v = textOf(e, key);
    if (std::find(out.begin(), out.end(), v) == out.end()) out.push_back(v);
  }
  return out;
}

}  // namespace

RunSections sweepSections(SiteWriter&, const ResultsRun& run) {
  RunSections s;
  const nlohmann::json& entries = run.summary;
  const std::string page = runPagePath(run);
  std::map<std::string, std::string> child_pages;  // a variant's folder name -> its page
  for (const auto& c : run.children) child_pages[c.dir.filename().string()] = runPagePath(c);
  const std::vector<std::string> metrics = metricNames(entries);
  const std::vector<std::string> variants = firstSeen(entries, "variant"), rows = firstSeen(entries, "row");
  const auto tableFrom = [&](const std::string& from) {
    Table t;
    t.head = {"variant", "row", "items"};
    for (const auto& m : metrics) t.head.push_back(escapeHtml(m));
    for (const auto& e : entries) {
      const std::string folder = fs::path(textOf(e, "dir")).filename().string();
      const auto it = child_pages.find(folder);
      const std::string name = textOf(e, "variant");
      std::vector<std::string> cells = {it == child_pages.end() ? escapeHtml(name) : link(SiteWriter::href(from, it->second), name),
                                        escapeHtml(textOf(e, "row")),
                                        number(e.value("samples", e.value("episodes", nlohmann::json())), 0)};
      for (const auto& m : metrics) cells.push_back(number(e.value(m, nlohmann::json())));
      t.rows.push_back(std::move(cells));
    }
    return tableHtml(t);
  };
  s.body = "<h2>Variants</h2>\n" + tableFrom(page) + "<div class=\"charts\">\n";
  for (const auto& m : metrics) {
    std::vector<ChartSeries> series;
    for (const auto& r : rows) {
      ChartSeries cs{r, {}, {}};
      for (const auto& v : variants) {
        const auto it = std::find_if(entries.begin(), entries.end(),
                                     [&](const nlohmann::json& e) { return textOf(e, "variant") == v && textOf(e, "row") == r; });
        cs.values.push_back(it == entries.end() ? std::nullopt : numberOf(it->value(m, nlohmann::json())));
      }
      series.push_back(std::move(cs));
    }
    s.body += barChart(m + " by variant", variants, series, "");
  }
  s.body += "</div>\n";
  s.overview = tableFrom("index.html");
  return s;
}

}  // namespace occloop::report
