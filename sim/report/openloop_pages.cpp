// The open loop's run page: the summary with intervals (ST-P3's metrics at 1, 2 and 3 s), the paired
// differences against the reference row, charts of both, and the report's BEV snapshots.

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "core/formats/file_io.hpp"
#include "core/formats/json_io.hpp"
#include "sim/report/html.hpp"
#include "sim/report/run_pages.hpp"

namespace occloop::report {
namespace fs = std::filesystem;
namespace {

const std::vector<std::string> kMainMetrics = {"l2_m", "collision_stp3", "collision_occupancy"};
constexpr double kPercent = 100.0;

std::vector<std::string> otherHorizonMetrics(const nlohmann::json& rows) {
  std::vector<std::string> out;
  for (const auto& r : rows) {
    for (const auto& [k, v] : r.items()) {
      const bool main = std::find(kMainMetrics.begin(), kMainMetrics.end(), k) != kMainMetrics.end();
      const bool ci = k.size() > 3 && k.substr(k.size() - 3) == "_ci";
      if (!main && !ci && v.is_array() && v.size() == 3 && v[0].is_number() && std::find(out.begin(), out.end(), k) == out.end()) {
        out.push_back(k);
      }
    }
  }
  return out;
}

std::string horizonCharts(const nlohmann::json& rows, const std::string& what) {
  std::string html = "<div class=\"charts\">\n";
  for (const auto& m : kMainMetrics) {
    std::vector<ChartSeries> series;
    const std::string ci_key = m == "l2_m" ? "l2_ci" : m + "_ci";
    const double scale = m == "l2_m" ? 1.0 : kPercent;
    for (const auto& r : rows) {
      ChartSeries s{textOf(r, "row"), {}, {}};
      const nlohmann::json v = r.value(m, nlohmann::json::array()), ci = r.value(ci_key, nlohmann::json::array());
      for (std::size_t h = 0; h < 3; ++h) {
        const auto value = h < v.size() ? numberOf(v[h]) : std::nullopt;
        s.values.push_back(value ? std::optional<double>(*value * scale) : std::nullopt);
        auto iv = h < ci.size() ? intervalOf(ci[h]) : std::nullopt;
        if (iv) iv = std::array<double, 2>{(*iv)[0] * scale, (*iv)[1] * scale};
        s.intervals.push_back(iv);
      }
      series.push_back(std::move(s));
    }
    html += barChart(what + m, {"1 s", "2 s", "3 s"}, series, m == "l2_m" ? "m" : "%");
  }
  return html + "</div>\n";
}

// The BEV snapshots and charts the open loop wrote (report/*.png, *.png), copied into the site.
std::string pictures(SiteWriter& site, const ResultsRun& run) {
  std::vector<fs::path> files;
  for (const fs::path& dir : {run.dir / "report", run.dir}) {
    if (!fs::is_directory(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file() && e.path().extension() == ".png") files.push_back(e.path());
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) return "";
  const std::string page = runPagePath(run);
  std::string html = "<h2>Pictures: BEV snapshots and the open loop's own charts</h2>\n<div class=\"gallery\">\n";
  std::set<std::string> taken;
  for (const auto& f : files) {
    // A name safe in a link ('#' or '%' in a file name would not be), distinct per folder.
    const std::string sub = f.parent_path() == run.dir ? "" : f.parent_path().filename().string() + "_";
    std::string name = fileFolderName(sub + f.filename().string());
    for (int n = 2; !taken.insert(name).second; ++n) name = fmt::format("{}_{}", n, fileFolderName(sub + f.filename().string()));
    const std::string rel = site.copy(f, "runs/" + run.id + "/files/" + name);
    html += fmt::format("<figure><a href=\"{0}\"><img src=\"{0}\" alt=\"{1}\"></a><figcaption>{1}</figcaption></figure>\n",
                        escapeHtml(SiteWriter::href(page, rel)), escapeHtml(f.filename().string()));
  }
  return html + "</div>\n";
}

}  // namespace

RunSections openLoopSections(SiteWriter& site, const ResultsRun& run) {
  RunSections s;
  const nlohmann::json& rows = run.summary;
  const std::string table = horizonTable(rows, kMainMetrics, kPercent);
  s.body = "<h2>Summary</h2>\n<p class=\"note\">Mean over the samples, 95% bootstrap interval beside it; collision rates in %.</p>\n" +
           table + horizonCharts(rows, "");
  if (const auto others = otherHorizonMetrics(rows); !others.empty()) {
    s.body += "<details><summary>The other conventions and collision variants</summary>\n" + horizonTable(rows, others, kPercent) +
              "</details>\n";
  }
  if (fs::is_regular_file(run.dir / "paired_differences.json")) {
    const nlohmann::json paired = readJsonFile(run.dir / "paired_differences.json");
    // the configured pairs, a table per reference ("pairs"), or every row against the first
    const nlohmann::json groups = paired.contains("pairs") && paired["pairs"].is_array() ? paired["pairs"] : nlohmann::json::array({paired});
    for (const auto& group : groups) {
      const nlohmann::json prow = group.value("rows", nlohmann::json::array());
      s.body += fmt::format("<h2>Paired differences against {}</h2>\n<p class=\"note\">Row minus reference on the same "
                            "samples, 95% paired bootstrap interval beside it.</p>\n",
                            escapeHtml(group.value("reference", "the first row")));
      s.body += horizonTable(prow, kMainMetrics, kPercent) + horizonCharts(prow, "difference: ");
    }
  }
  s.body += pictures(site, run);
  s.overview = "<p class=\"note\">At 3 s; collision rates in %.</p>\n" + horizonTable(rows, kMainMetrics, kPercent, {2});
  return s;
}

}  // namespace occloop::report
