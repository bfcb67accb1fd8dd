#pragma once
// Comparisons across closed-loop rows: paired score differences on the same scenarios (with a
// bootstrap interval over scenarios), and how well an open-loop ranking of the rows predicts
// their closed-loop ranking (Spearman's rho and Kendall's tau-b over the rows found in both).

#include <nlohmann/json.hpp>
#include <array>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "sim/pipeline/bootstrap.hpp"
#include "sim/pipeline/row_pairs.hpp"

namespace occloop {

struct ScorePairedDifference {
  std::string row, versus;
  int scenarios = 0;         // scenarios both rows ran
  IntervalEstimate score;    // mean of (row - versus) per scenario, interval over scenarios
};

// The paired differences' bootstrap seed of an experiment seeded `experiment_seed` (its own draws
// apart from the summary's).
inline std::uint64_t pairedBootstrapSeed(std::uint64_t experiment_seed) { return experiment_seed + 3; }

// Each pair's row against its versus row on the scenarios both ran (episode lines of
// results.jsonl with "row", "episode", "scenario" and "score"; only the episodes in `wanted`): per
// scenario the difference of the rows' mean scores over its seeds, the mean and its interval over
// scenarios.
std::vector<ScorePairedDifference> pairedDifferences(const std::vector<nlohmann::json>& lines,
                                                const std::vector<RowPair>& pairs,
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

// A row's measurements side by side: the open loop's L2, collision and occupancy-based collision at
// its last horizon (3 s), this run's score, and another closed-loop run's score (--rank-against:
// the closed loop on logs beside PDMS).
struct JoinedRow {
  std::string row;
  std::optional<double> l2_m, collision, collision_occupancy;  // the open loop's summary, where it has the row
  std::optional<IntervalEstimate> score;                       // this run (none: no episode)
  std::optional<double> other_score;                           // the other run's summary, where it has the row
  // This run's mean score over the key frames the open loop scored for the row (lines with a
  // "sample": PDMS), and how many: the same samples in both measurements.
  std::optional<double> score_on_open_samples;
  int open_samples_scored = 0;
};

// Rows in this run's order; a summary that is null is left out (its columns stay empty).
std::vector<JoinedRow> joinMeasurements(const std::vector<std::pair<std::string, std::optional<IntervalEstimate>>>& scores,
                                        const nlohmann::json& open_summary, const nlohmann::json& other_summary);
// Fills score_on_open_samples from this run's lines (in `wanted`, with "sample") and the open
// loop's results lines ("row", "sample").
void addScoresOnOpenSamples(std::vector<JoinedRow>& rows, const std::vector<nlohmann::json>& lines,
                            const std::set<std::string>& wanted, const std::vector<nlohmann::json>& open_lines);
// The table, with `score_name` for this run's column and `other_name` for the other run's.
std::string joinedMarkdown(const std::vector<JoinedRow>& rows, const std::string& score_name,
                           const std::string& other_name, bool with_open, bool with_other);
nlohmann::ordered_json joinedJson(const std::vector<JoinedRow>& rows);

// The paired differences' table: one reference in its title, several in a column.
std::string pairedMarkdown(const std::vector<ScorePairedDifference>& paired);
std::string comparisonMarkdown(const std::vector<ScorePairedDifference>& paired, const std::vector<RankAgreement>& ranks);

}  // namespace occloop
