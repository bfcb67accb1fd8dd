#pragma once
// The open-loop summary: per row, each metric's mean at 1, 2 and 3 s with its 95% bootstrap
// interval over scenes, from the lines of results.jsonl; summary.json and the markdown tables.

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "sim/pipeline/bootstrap.hpp"

namespace occloop {

// One metric at the horizons 1, 2 and 3 s.
struct HorizonMetric {
  std::array<IntervalEstimate, 3> at{};
  std::array<double, 3> means() const { return {at[0].mean, at[1].mean, at[2].mean}; }
  std::array<std::array<double, 2>, 3> intervals() const { return {at[0].ci, at[1].ci, at[2].ci}; }
};

struct OpenLoopSummaryRow {
  std::string name;
  int samples = 0;
  HorizonMetric l2, col, col_occ;            // stp3 convention: box GT and exact occupancy
  HorizonMetric l2_uniad, col_uniad, col_any;  // uniad (the value at step 2T) and any (rotated box, any up to T)
  HorizonMetric col_exact, col_point;          // stp3_exact (the exact box) and ST-P3's point metric (obj_col)
  // Collisions with obstacles that vehicle + pedestrian boxes leave out (occupancy minus boxes).
  HorizonMetric col_invisible;
  HorizonMetric col_occ_any;  // any collision up to T of the rotated box with the occupancy
  // The fraction of samples whose expert path passes within 2 m of a box-invisible obstacle.
  double exposed = std::nan("");
  bool has_occ_metric = false;
  std::string missing;  // why the row has no numbers
};

struct SummaryOptions {
  int bootstrap = 1000;
  std::uint64_t seed = 0;
};

// The summary of one row over the lines of results.jsonl whose sample is in `wanted` (a resumed
// file may hold more, e.g. from a run with a larger max_samples). `missing` is the row's reason
// when it has no line.
OpenLoopSummaryRow summarizeRow(const std::string& label, const std::vector<nlohmann::json>& lines,
                                const std::set<std::string>& wanted, const std::string& missing,
                                const SummaryOptions& options);

// A row minus the reference row on the samples both have: L2, Col (stp3) and Col-occ at 1, 2 and
// 3 s. The per-sample differences are resampled by scene, so both rows move together (the same
// resamples for both): the interval of the difference, not of each row.
struct OpenLoopPairedDifference {
  std::string row;
  int samples = 0;  // shared with the reference
  HorizonMetric l2, col, col_occ;
};

// Every row of `labels` but the reference, in order; rows without shared samples are left out.
std::vector<OpenLoopPairedDifference> pairedDifferences(const std::string& reference, const std::vector<std::string>& labels,
                                                const std::vector<nlohmann::json>& lines,
                                                const std::set<std::string>& wanted, const SummaryOptions& options);
std::string pairedDifferencesMarkdown(const std::string& reference, const std::vector<OpenLoopPairedDifference>& diffs);
nlohmann::ordered_json pairedDifferencesJson(const std::string& reference, const std::vector<OpenLoopPairedDifference>& diffs);

// summary.json: a list of rows with every metric, interval and the reason of missing rows.
nlohmann::ordered_json summaryJson(const std::vector<OpenLoopSummaryRow>& rows);
std::string summaryMarkdown(const std::vector<OpenLoopSummaryRow>& rows);
// The same with the main table split into parts: a row whose label is a key of `captions` starts
// a new part under that caption.
std::string summaryMarkdown(const std::vector<OpenLoopSummaryRow>& rows, const std::map<std::string, std::string>& captions);

}  // namespace occloop
