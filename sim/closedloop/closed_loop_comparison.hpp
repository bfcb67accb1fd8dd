#pragma once
// Comparisons across closed-loop rows: paired score differences on the same scenarios (with a
// bootstrap interval over scenarios), and how well an open-loop ranking of the rows predicts
// their closed-loop ranking (Spearman's rho and Kendall's tau-b over the rows found in both).

#include <nlohmann/json.hpp>
#include <array>
#include <set>
#include <string>
#include <vector>

#include "sim/pipeline/bootstrap.hpp"

namespace occloop {

struct PairedDifference {
  std::string row, versus;
  int scenarios = 0;         // scenarios both rows ran
  IntervalEstimate score;    // mean of (row - versus) per scenario, interval over scenarios
};

// Every row against `reference` on the scenarios both ran (episode lines of results.jsonl with
// "row", "episode", "scenario" and "score"; only the episodes in `wanted`).
std::vector<PairedDifference> pairedDifferences(const std::vector<nlohmann::json>& lines,
                                                const std::vector<std::string>& rows, const std::string& reference,
                                                const std::set<std::string>& wanted, int bootstrap, std::uint64_t seed);

// Rank correlations with average ranks for ties; NaN for fewer than two values or no spread.
double spearmanRho(const std::vector<double>& a, const std::vector<double>& b);
double kendallTauB(const std::vector<double>& a, const std::vector<double>& b);

struct RankAgreement {
  std::string open_metric;  // e.g. "l2_m" (mean over its horizons)
  std::vector<std::string> rows;
  double spearman = 0.0, kendall = 0.0;  // > 0: a better open-loop metric goes with a better score
  // Where both loops ran the same scenes (the closed loop on the open loop's logs): Spearman over
  // them and its 95% interval from resampling them; 0 scenes: not computed.
  int scenes = 0;
  IntervalEstimate spearman_over_scenes;
};

// The rows of an open-loop summary.json (an array of rows with "row" and the metrics, each a
// number or a list over horizons; lower is better) matched by name with closed-loop scores.
std::vector<RankAgreement> openClosedAgreement(const nlohmann::json& open_summary,
                                               const std::vector<std::pair<std::string, double>>& closed_scores);

std::string comparisonMarkdown(const std::vector<PairedDifference>& paired, const std::vector<RankAgreement>& ranks);

}  // namespace occloop
