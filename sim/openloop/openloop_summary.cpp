#include "sim/openloop/openloop_summary.hpp"

#include <fmt/format.h>

#include <map>

namespace occloop {
namespace {

using Row = OpenLoopSummaryRow;

// How a line's per-step list becomes one value at a horizon of `steps` steps.
enum class Reduce {
  MeanOfFirst,  // the mean of the first `steps` values, summed in order (stp3)
  AtLast,       // the value at step `steps` (uniad)
  AnyOfFirst,   // 1 if any of the first `steps` values is set (any)
};

struct MetricSpec {
  HorizonMetric Row::*field;
  const char* key;  // the per-step list in the results line
  Reduce reduce;
  int seed_offset;  // each metric and horizon draws its own resamples: seed + offset + horizon index
};

constexpr MetricSpec kMetrics[] = {
    {&Row::l2, "l2", Reduce::MeanOfFirst, 0},
    {&Row::col, "col_stp3", Reduce::MeanOfFirst, 10},
    {&Row::col_occ, "col_occ", Reduce::MeanOfFirst, 20},
    {&Row::l2_uniad, "l2", Reduce::AtLast, 30},
    {&Row::col_uniad, "col_uniad", Reduce::AtLast, 40},
    {&Row::col_any, "col_any", Reduce::AnyOfFirst, 50},
    {&Row::col_invisible, "col_invisible", Reduce::MeanOfFirst, 60},
    {&Row::col_occ_any, "col_occ_any", Reduce::AnyOfFirst, 70},
    {&Row::col_exact, "col_stp3_exact", Reduce::MeanOfFirst, 80},
    {&Row::col_point, "col_stp3_point", Reduce::MeanOfFirst, 90},
};

double reduce(const std::vector<double>& v, int steps, Reduce how) {
  switch (how) {
    case Reduce::MeanOfFirst: {
      double sum = 0;
      for (int k = 0; k < steps; ++k) sum += v.at(k);
      return sum / steps;
    }
    case Reduce::AtLast:
      return v.at(steps - 1);
    case Reduce::AnyOfFirst:
      for (int k = 0; k < steps; ++k) {
        if (v.at(k) != 0) return 1.0;
      }
      return 0.0;
  }
  return 0.0;
}

std::string interval(const IntervalEstimate& e, double scale) {
  return fmt::format("| {:.2f} [{:.2f}, {:.2f}] ", scale * e.mean, scale * e.ci[0], scale * e.ci[1]);
}

std::string mainTable(const std::vector<Row>& rows, const std::map<std::string, std::string>& captions = {}) {
  const std::string header =
      "| row | samples | L2 1s | L2 2s | L2 3s | Col 1s % | Col 2s % | Col 3s % | Col-occ 1s % | Col-occ 2s % | Col-occ 3s % |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::string md;
  for (const auto& r : rows) {
    if (const auto c = captions.find(r.name); c != captions.end()) {
      md += (md.empty() ? "" : "\n") + c->second + "\n\n" + header;
    } else if (md.empty()) {
      md = header;
    }
    if (r.samples == 0) {
      md += fmt::format("| {} | missing: {} |||||||||\n", r.name, r.missing);
      continue;
    }
    md += fmt::format("| {} | {} ", r.name, r.samples);
    for (int h = 0; h < 3; ++h) md += interval(r.l2.at[h], 1.0);
    for (int h = 0; h < 3; ++h) md += interval(r.col.at[h], 100.0);
    for (int h = 0; h < 3; ++h) md += r.has_occ_metric ? interval(r.col_occ.at[h], 100.0) : "| - ";
    md += "|\n";
  }
  return md;
}

std::string conventionsTable(const std::vector<Row>& rows) {
  std::string md =
      "\n| row | L2 1s (uniad) | L2 2s | L2 3s | Col 1s % (uniad) | Col 2s % | Col 3s % | Col 1s % (any) | Col 2s % | Col 3s % "
      "| Col 1s % (stp3_exact) | Col 2s % | Col 3s % | point 1s % (stp3) | point 2s % | point 3s % |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  const auto cell = [](double v, double scale) { return std::isnan(v) ? std::string("| - ") : fmt::format("| {:.2f} ", scale * v); };
  for (const auto& r : rows) {
    if (r.samples == 0) continue;
    md += "| " + r.name + " ";
    for (int h = 0; h < 3; ++h) md += cell(r.l2_uniad.at[h].mean, 1.0);
    for (int h = 0; h < 3; ++h) md += cell(r.col_uniad.at[h].mean, 100.0);
    for (int h = 0; h < 3; ++h) md += cell(r.col_any.at[h].mean, 100.0);
    for (int h = 0; h < 3; ++h) md += cell(r.col_exact.at[h].mean, 100.0);
    for (int h = 0; h < 3; ++h) md += cell(r.col_point.at[h].mean, 100.0);
    md += "|\n";
  }
  return md;
}

std::string invisibleTable(const std::vector<Row>& rows) {
  std::string md =
      "\n| row | Col-invisible 1s % | Col-invisible 2s % | Col-invisible 3s % | Col-occ 3s % (any) | expert within 2 m of one % |\n"
      "|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    if (r.samples == 0 || !r.has_occ_metric || std::isnan(r.col_invisible.at[0].mean)) continue;
    md += "| " + r.name + " ";
    for (int h = 0; h < 3; ++h) md += interval(r.col_invisible.at[h], 100.0);
    md += std::isnan(r.col_occ_any.at[2].mean) ? "| - " : interval(r.col_occ_any.at[2], 100.0);
    md += std::isnan(r.exposed) ? "| - |\n" : fmt::format("| {:.1f} |\n", 100 * r.exposed);
  }
  return md;
}

constexpr const char* kLegend =
    "\nL2 and Col: the stp3 convention, ST-P3's PlanningMetric sample by sample (LiDAR-origin tracks, the unrotated "
    "ego box as ST-P3's fixed 32-cell pattern shifted by each pose and truncated to the grid, indices clipped to "
    "it; box GT of the metric's classes); Col-occ: the exact box (stp3_exact) against the exact occupancy "
    "(foreground, manmade, vegetation). [a, b]: 95% bootstrap interval over scenes. uniad: UniAD's metric, the value at step 2T; any: "
    "any collision up to T with the ego box rotated with the pose (box GT); stp3_exact: the stp3 averages with "
    "the exact box (every cell centre inside it, no truncation); point: ST-P3's obj_col, the pose's own cell. "
    "Col-invisible: the exact box against the obstacles that "
    "vehicle + pedestrian boxes leave out (occupancy cells more than a cell from every GT box: loads past "
    "the body, cones, barriers, background); the last column: samples whose expert path passes within 2 m of "
    "such an obstacle. Col-occ (any): any collision up to 3 s of the rotated ego box with the exact occupancy.\n";

}  // namespace

OpenLoopSummaryRow summarizeRow(const std::string& label, const std::vector<nlohmann::json>& lines,
                                const std::set<std::string>& wanted, const std::string& missing,
                                const SummaryOptions& options) {
  Row row;
  row.name = label;
  constexpr std::size_t kCount = std::size(kMetrics);
  // [metric][horizon]: scene -> per-sample values.
  std::array<std::array<std::map<std::string, std::vector<double>>, 3>, kCount> values;
  int exposed = 0, with_exposure = 0;
  for (const auto& j : lines) {
    if (j["row"] != label || !wanted.count(j["sample"].get<std::string>())) continue;
    ++row.samples;
    const std::string scene = j["scene"];
    if (j.contains("exposed")) {
      ++with_exposure;
      exposed += j["exposed"].get<bool>() ? 1 : 0;
    }
    row.has_occ_metric = row.has_occ_metric || j.contains("col_occ");
    for (std::size_t m = 0; m < kCount; ++m) {
      if (!j.contains(kMetrics[m].key)) continue;  // a line written before the metric existed
      const auto steps = j[kMetrics[m].key].get<std::vector<double>>();
      for (int h = 0; h < 3; ++h) values[m][h][scene].push_back(reduce(steps, 2 * (h + 1), kMetrics[m].reduce));
    }
  }
  if (with_exposure > 0) row.exposed = double(exposed) / with_exposure;
  if (row.samples == 0) row.missing = missing.empty() ? "no sample" : missing;
  for (std::size_t m = 0; m < kCount; ++m) {
    for (int h = 0; h < 3; ++h) {
      (row.*kMetrics[m].field).at[h] = bootstrapMean(values[m][h], options.bootstrap, options.seed + kMetrics[m].seed_offset + h);
    }
  }
  return row;
}

nlohmann::ordered_json summaryJson(const std::vector<OpenLoopSummaryRow>& rows) {
  nlohmann::ordered_json js = nlohmann::ordered_json::array();
  for (const auto& r : rows) {
    js.push_back({{"row", r.name},
                  {"samples", r.samples},
                  {"l2_m", r.l2.means()},
                  {"l2_ci", r.l2.intervals()},
                  {"collision_stp3", r.col.means()},
                  {"collision_stp3_ci", r.col.intervals()},
                  {"collision_occupancy", r.col_occ.means()},
                  {"collision_occupancy_ci", r.col_occ.intervals()},
                  {"l2_uniad_m", r.l2_uniad.means()},
                  {"collision_uniad", r.col_uniad.means()},
                  {"collision_any", r.col_any.means()},
                  {"collision_stp3_exact", r.col_exact.means()},
                  {"collision_stp3_point", r.col_point.means()},
                  {"collision_box_invisible", r.col_invisible.means()},
                  {"collision_box_invisible_ci", r.col_invisible.intervals()},
                  {"collision_occupancy_any", r.col_occ_any.means()},
                  {"collision_occupancy_any_ci", r.col_occ_any.intervals()},
                  {"exposed_fraction", r.exposed},
                  {"missing", r.missing}});
  }
  return js;
}

namespace {

// Per metric (l2, col, col_occ): horizon -> scene -> the row's minus the reference's value per sample.
using PairedValues = std::array<std::array<std::map<std::string, std::vector<double>>, 3>, 3>;

PairedValues pairedValues(const std::map<std::string, const nlohmann::json*>& reference,
                          const std::map<std::string, const nlohmann::json*>& row, int& samples) {
  constexpr const char* kKeys[] = {"l2", "col_stp3", "col_occ"};
  PairedValues v;
  for (const auto& [sample, line] : row) {
    const auto ref = reference.find(sample);
    if (ref == reference.end()) continue;
    ++samples;
    for (int m = 0; m < 3; ++m) {
      if (!line->contains(kKeys[m]) || !ref->second->contains(kKeys[m])) continue;
      const auto a = (*line)[kKeys[m]].get<std::vector<double>>(), b = (*ref->second)[kKeys[m]].get<std::vector<double>>();
      const std::string scene = (*line)["scene"];
      for (int h = 0; h < 3; ++h) {
        const int steps = 2 * (h + 1);
        v[m][h][scene].push_back(reduce(a, steps, Reduce::MeanOfFirst) - reduce(b, steps, Reduce::MeanOfFirst));
      }
    }
  }
  return v;
}

std::string signedInterval(const IntervalEstimate& e, double scale) {
  return fmt::format("| {:+.2f} [{:+.2f}, {:+.2f}] ", scale * e.mean, scale * e.ci[0], scale * e.ci[1]);
}

}  // namespace

std::vector<OpenLoopPairedDifference> pairedDifferences(const std::string& reference, const std::vector<std::string>& labels,
                                                const std::vector<nlohmann::json>& lines,
                                                const std::set<std::string>& wanted, const SummaryOptions& options) {
  std::map<std::string, std::map<std::string, const nlohmann::json*>> by_row;  // row -> sample -> line
  for (const auto& j : lines) {
    const std::string sample = j["sample"];
    if (wanted.count(sample)) by_row[j["row"].get<std::string>()][sample] = &j;
  }
  std::vector<OpenLoopPairedDifference> out;
  for (const auto& label : labels) {
    if (label == reference || !by_row.count(label)) continue;
    OpenLoopPairedDifference d;
    d.row = label;
    const PairedValues v = pairedValues(by_row[reference], by_row[label], d.samples);
    if (d.samples == 0) continue;
    HorizonMetric OpenLoopPairedDifference::*fields[] = {&OpenLoopPairedDifference::l2, &OpenLoopPairedDifference::col, &OpenLoopPairedDifference::col_occ};
    for (int m = 0; m < 3; ++m) {
      // The same seed for every row and metric: scene resamples are shared across the table.
      for (int h = 0; h < 3; ++h) (d.*fields[m]).at[h] = bootstrapMean(v[m][h], options.bootstrap, options.seed + 100 + h);
    }
    out.push_back(d);
  }
  return out;
}

std::string pairedDifferencesMarkdown(const std::string& reference, const std::vector<OpenLoopPairedDifference>& diffs) {
  std::string md = fmt::format(
      "\n## Paired differences (row - {}, same samples)\n\n"
      "| row | samples | L2 1s | L2 2s | L2 3s | Col 1s % | Col 2s % | Col 3s % | Col-occ 1s % | Col-occ 2s % | Col-occ 3s % |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n",
      reference);
  for (const auto& d : diffs) {
    md += fmt::format("| {} | {} ", d.row, d.samples);
    for (int h = 0; h < 3; ++h) md += signedInterval(d.l2.at[h], 1.0);
    for (int h = 0; h < 3; ++h) md += signedInterval(d.col.at[h], 100.0);
    for (int h = 0; h < 3; ++h) md += std::isnan(d.col_occ.at[h].mean) ? "| - " : signedInterval(d.col_occ.at[h], 100.0);
    md += "|\n";
  }
  md += "\nNegative: fewer metres or collisions than the reference. [a, b]: 95% bootstrap interval of the "
        "difference over scenes, the per-sample differences resampled together (an interval that excludes 0 is a "
        "difference the scenes support).\n";
  return md;
}

nlohmann::ordered_json pairedDifferencesJson(const std::string& reference, const std::vector<OpenLoopPairedDifference>& diffs) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const auto& d : diffs) {
    rows.push_back({{"row", d.row},
                    {"samples", d.samples},
                    {"l2_m", d.l2.means()},
                    {"l2_ci", d.l2.intervals()},
                    {"collision_stp3", d.col.means()},
                    {"collision_stp3_ci", d.col.intervals()},
                    {"collision_occupancy", d.col_occ.means()},
                    {"collision_occupancy_ci", d.col_occ.intervals()}});
  }
  return {{"reference", reference}, {"rows", rows}};
}

std::string summaryMarkdown(const std::vector<OpenLoopSummaryRow>& rows) {
  return mainTable(rows) + conventionsTable(rows) + invisibleTable(rows) + kLegend;
}

std::string summaryMarkdown(const std::vector<OpenLoopSummaryRow>& rows, const std::map<std::string, std::string>& captions) {
  return mainTable(rows, captions) + conventionsTable(rows) + invisibleTable(rows) + kLegend;
}

}  // namespace occloop
