#pragma once
// The reports of a regression run, from its result lines (results.jsonl): summary.json, summary.md
// and junit.xml. Pure functions of the lines, so that merged shards give the unsharded run's files.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/closedloop/closed_loop_comparison.hpp"

namespace occloop {

// The paired differences a regression reports (the experiment's `paired`, its bootstrap), kept in
// summary.json ("pairing") so that merged shards report the same.
struct RegressPairing {
  std::vector<RowPair> pairs;  // empty: every row against the first
  int bootstrap = 1000;
  std::uint64_t seed = pairedBootstrapSeed(0);
};

struct RegressReport {
  int cases = 0, passed = 0, failed = 0, expected_failures = 0, unexpected_passes = 0, errors = 0;
  int regressions = -1;  // against a baseline (-1: none given)
  // Without a baseline: no case failed or erred; with one: nothing regressed against it.
  bool ok() const { return regressions >= 0 ? regressions == 0 : failed == 0 && errors == 0; }
};

// Counts of the lines' statuses.
RegressReport regressCounts(const std::vector<nlohmann::json>& lines);

// The pairs' score differences over the cases that did not err: per scenario the difference of the
// rows' mean scores over its seeds, the mean and its interval over scenarios.
std::vector<ScorePairedDifference> regressPairedDifferences(const std::vector<nlohmann::json>& lines,
                                                            const std::vector<std::string>& rows,
                                                            const RegressPairing& pairing);
// The pairing a summary.json records (the defaults where it has none: a run written before it).
RegressPairing pairingOfSummary(const nlohmann::json& summary);

// summary.json: per row the counts, the mean score and at-fault collisions over its cases and, per
// scenario, the score's spread over seeds; the paired differences and their pairing; per case its
// status and failed criteria.
nlohmann::ordered_json regressSummaryJson(const std::vector<nlohmann::json>& lines, const std::vector<std::string>& rows,
                                          const RegressPairing& pairing = {});
// summary.md: the per-row table, the paired differences, then scenario x row (status and score,
// seeds summarized).
std::string regressSummaryMarkdown(const std::vector<nlohmann::json>& lines, const std::vector<std::string>& rows,
                                   const RegressPairing& pairing = {});
// JUnit XML: a testsuite per row, a testcase per scenario x seed; fail -> <failure> naming the
// criteria, error -> <error> with the reason, xfail -> <skipped> ("expected failure: ...").
std::string junitXml(const std::vector<nlohmann::json>& lines, const std::vector<std::string>& rows);

// Writes the three files into `out` and returns the counts.
RegressReport writeRegressReport(const std::vector<nlohmann::json>& lines, const std::vector<std::string>& rows,
                                 const std::filesystem::path& out, const RegressPairing& pairing = {});

}  // namespace occloop
