#include "sim/openloop/openloop_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/image_io.hpp"
#include "core/image/canvas.hpp"
#include "core/viz/charts.hpp"

namespace occloop {
namespace fs = std::filesystem;

namespace {

// Values in percent (scale 100) or metres (1) with their intervals; NaN where `has` is false.
BarSeries barSeries(const std::string& name, Rgb color, const std::vector<const OpenLoopSummaryRow*>& rows,
                    HorizonMetric OpenLoopSummaryRow::*metric, int h, double scale, bool require_occ) {
  BarSeries s{name, color, {}, {}, {}};
  const double nan = std::nan("");
  for (const auto* r : rows) {
    const bool has = !require_occ || r->has_occ_metric;
    const IntervalEstimate& e = (r->*metric).at[h];
    s.value.push_back(has ? scale * e.mean : nan);
    s.lo.push_back(has ? scale * e.ci[0] : nan);
    s.hi.push_back(has ? scale * e.ci[1] : nan);
  }
  return s;
}

std::vector<std::string> writeCharts(const std::vector<OpenLoopSummaryRow>& summary, const fs::path& dir) {
  std::vector<std::string> cats;
  std::vector<const OpenLoopSummaryRow*> rows;
  for (const auto& r : summary) {
    if (r.samples == 0) continue;
    cats.push_back(r.name);
    rows.push_back(&r);
  }
  std::vector<std::string> files;
  if (rows.empty()) return files;
  for (int h = 0; h < 3; ++h) {
    const BarSeries box = barSeries("Col (stp3: box GT)", {90, 130, 200}, rows, &OpenLoopSummaryRow::col, h, 100, false);
    const BarSeries occ =
        barSeries("Col-occ (exact occupancy)", {220, 120, 50}, rows, &OpenLoopSummaryRow::col_occ, h, 100, true);
    const std::string file = fmt::format("collision_{}s.png", h + 1);
    writePng(dir / file, barChart(fmt::format("Collision rate at {} s (mean of the steps up to {} s, 95% CI over scenes)", h + 1, h + 1),
                                  "collision rate (%)", cats, {box, occ}));
    files.push_back(file);
  }
  std::vector<BarSeries> l2;
  const Rgb colors[3] = {{150, 200, 150}, {80, 160, 90}, {30, 100, 40}};
  for (int h = 0; h < 3; ++h) {
    l2.push_back(barSeries(fmt::format("L2 {} s", h + 1), colors[h], rows, &OpenLoopSummaryRow::l2, h, 1, false));
  }
  writePng(dir / "l2.png", barChart("L2 to the GT trajectory (stp3 convention, 95% CI over scenes)", "L2 (m)", cats, l2));
  files.push_back("l2.png");
  return files;
}

bool anyOccupancyCollision(const nlohmann::json& line) {
  for (int c : line["col_occ"].get<std::vector<int>>()) {
    if (c) return true;
  }
  return false;
}

}  // namespace

std::array<std::size_t, 2> comparedRows(const OpenLoopReportConfig& config, const std::vector<std::string>& labels) {
  std::vector<std::string> compare = config.compare;
  if (compare.empty()) {
    for (std::size_t r = 0; r < labels.size() && compare.size() < 2; ++r) compare.push_back(labels[r]);
  }
  if (!config.compare.empty() && compare.size() != 2) {
    throw ConfigError("open-loop config: report.compare names two rows, not " + std::to_string(compare.size()));
  }
  if (labels.empty()) throw ConfigError("open-loop config: no rows");
  if (compare.size() < 2) compare.assign(2, labels[0]);  // one row: nothing can disagree
  std::array<std::size_t, 2> idx{};
  for (int k = 0; k < 2; ++k) {
    const auto it = std::find(labels.begin(), labels.end(), compare[k]);
    if (it == labels.end()) throw ConfigError("open-loop config: report.compare names no row '" + compare[k] + "'");
    idx[k] = static_cast<std::size_t>(it - labels.begin());
  }
  return idx;
}

std::vector<Disagreement> disagreements(const std::vector<nlohmann::json>& lines, const std::set<std::string>& wanted,
                                        const std::array<std::string, 2>& rows) {
  std::map<std::string, std::array<int, 2>> verdict;  // sample -> [row] 1 collides, 0 not, -1 unknown
  std::vector<std::string> order;
  for (const auto& j : lines) {
    for (int k = 0; k < 2; ++k) {
      if (j["row"] != rows[k] || !j.contains("col_occ")) continue;
      const std::string sample = j["sample"];
      if (!wanted.count(sample)) continue;
      if (!verdict.count(sample)) {
        verdict[sample] = {-1, -1};
        order.push_back(sample);
      }
      verdict[sample][k] = anyOccupancyCollision(j) ? 1 : 0;
    }
  }
  std::vector<Disagreement> out;
  for (const auto& sample : order) {
    const auto v = verdict[sample];
    if (v[0] < 0 || v[1] < 0 || v[0] == v[1]) continue;
    out.push_back({sample, {v[0] == 1, v[1] == 1}});
  }
  return out;
}

void writeOpenLoopReport(const fs::path& report_dir, const OpenLoopReportConfig& config,
                         const std::vector<OpenLoopSummaryRow>& summary, const std::vector<std::string>& labels,
                         const std::vector<nlohmann::json>& lines, const std::set<std::string>& wanted,
                         const SnapshotPanel& panel) {
  fs::create_directories(report_dir);
  const std::vector<std::string> charts = writeCharts(summary, report_dir);
  const std::array<std::size_t, 2> idx = comparedRows(config, labels);
  const std::array<std::string, 2> compare = {labels[idx[0]], labels[idx[1]]};
  std::vector<std::string> snapshots;
  for (const Disagreement& d : disagreements(lines, wanted, compare)) {
    if (static_cast<int>(snapshots.size()) >= config.snapshots) break;
    std::vector<ImageRGB> panels;
    for (int k = 0; k < 2; ++k) {
      auto image = panel(d.sample, idx[k], d.collides[k]);
      if (!image) break;
      panels.push_back(std::move(*image));
    }
    if (panels.size() != 2) continue;
    Canvas both(panels[0].width + panels[1].width, std::max(panels[0].height, panels[1].height));
    both.blit(panels[0], 0, 0);
    both.blit(panels[1], panels[0].width, 0);
    const std::string file = "snapshot_" + d.sample.substr(0, 12) + ".png";
    writePng(childPath(report_dir, file, "sample token"), both.toImage());
    snapshots.push_back(file);
  }
  std::string md = "# Open-loop comparison\n\n" + summaryMarkdown(summary) + "\n";
  for (const auto& f : charts) md += "![" + f + "](" + f + ")\n\n";
  md += fmt::format("## Samples where '{}' and '{}' disagree (occupancy-based collision)\n\n", compare[0], compare[1]);
  if (snapshots.empty()) md += "None among the samples run.\n";
  for (const auto& f : snapshots) md += "![" + f + "](" + f + ")\n\n";
  writeFileAtomically(report_dir / "README.md", md);
}

}  // namespace occloop
