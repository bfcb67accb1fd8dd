#pragma once
// The open-loop report folder (<out>/report): collision bar charts per horizon (box GT and exact
// occupancy, with their intervals), an L2 chart, and side-by-side BEV snapshots of samples where
// the two compared rows disagree on the occupancy-based collision; README.md shows them all.

#include <array>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "core/image/image.hpp"
#include "sim/openloop/openloop_summary.hpp"

namespace occloop {

// The report's settings (the `report:` block of an open-loop experiment).
struct OpenLoopReportConfig {
  std::vector<std::string> compare;  // two row labels; empty: the first two rows
  int snapshots = 4;
  template <class A>
  void visit(A& a) {
    a("compare", compare);
    a("snapshots", snapshots, Domain::closed(0, 10000));
  }
};

// The indices of the two compared rows in `labels` (one row: that row twice, so that nothing
// disagrees). Throws ConfigError when `compare` names other than two rows or a row that is not there.
std::array<std::size_t, 2> comparedRows(const OpenLoopReportConfig& config, const std::vector<std::string>& labels);

// A sample on which the two rows' occupancy-based collision verdicts differ.
struct Disagreement {
  std::string sample;
  std::array<bool, 2> collides{};
};
// In the order of `lines`, over the samples in `wanted`, where both rows have the occupancy metric.
std::vector<Disagreement> disagreements(const std::vector<nlohmann::json>& lines, const std::set<std::string>& wanted,
                                        const std::array<std::string, 2>& rows);

// Draws one row's plan on a sample (nullopt: the row cannot plan it).
using SnapshotPanel = std::function<std::optional<ImageRGB>(const std::string& sample, std::size_t row, bool collides)>;

// Writes <report_dir>/{collision_{1,2,3}s.png, l2.png, snapshot_*.png, README.md}.
void writeOpenLoopReport(const std::filesystem::path& report_dir, const OpenLoopReportConfig& config,
                         const std::vector<OpenLoopSummaryRow>& summary, const std::vector<std::string>& labels,
                         const std::vector<nlohmann::json>& lines, const std::set<std::string>& wanted,
                         const SnapshotPanel& panel);

}  // namespace occloop
