#pragma once
// `occloop regress`: a scenario library x the rows of a closed-loop experiment, each case (scenario,
// seed, row) in its own `occloop closedloop` process (libsumo runs one simulation per process), a
// bounded number at a time. Into the results folder:
//   results.jsonl     a line per case as it finishes (a rerun runs only what is missing; an edited
//                     row or scenario is rerun): status, the criteria that failed, the episode's
//                     metrics, the case's folder and log
//   cases/<scenario>/seed<seed>/<row>/   the child's own closed-loop folder and log.txt
//   cases/<scenario>/seed<seed>/<name>@<seed>.expert.json   the expert run its rows share
//   scenarios/        every scenario as resolved (the exact input of each result)
//   summary.md / summary.json   per row: cases passed, failed, expected failures, errors; score and
//                     collisions over the library with the spread over seeds; per scenario x row
//   junit.xml         one test case per scenario x seed x row, the failed criteria in the message
//
// A case's status: pass; fail (a criterion failed that the scenario does not expect to fail for the
// row); xfail (exactly the expected criteria failed, or a subset of them); xpass (an expected
// failure did not happen: reported, not an error); error (the process crashed, timed out or wrote
// no result: the reason and the log's path). The run exits non-zero when a case failed or erred.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/closedloop/scenario.hpp"
#include "sim/regress/regression_report.hpp"

namespace occloop {

struct RegressOptions {
  std::vector<std::filesystem::path> inputs;  // scenario files and folders of them
  std::filesystem::path config;               // a closed-loop experiment: rows, params, scoring
  std::filesystem::path out;
  std::vector<std::string> tags;              // run scenarios with any of these tags (empty: all)
  int jobs = 1;
  double timeout_s = 900;                     // per case
  int shard_index = 1, shard_count = 1;       // run shard i of N (by scenario)
  std::filesystem::path program;              // the occloop executable the cases run
  std::filesystem::path baseline;             // a stored run to compare with (empty: none)
  std::filesystem::path tolerances;           // what counts as a regression (empty: the defaults)
  std::filesystem::path update_baseline;      // write this run's results as a baseline there
};

// The .yaml files of the inputs (a folder's own files, not its subfolders'), sorted, each once.
std::vector<std::filesystem::path> scenarioFiles(const std::vector<std::filesystem::path>& inputs);

struct LibraryScenario {
  std::filesystem::path file;
  ScenarioConfig config;
};
// Loads every file; throws ConfigError listing every file's error (not only the first).
std::vector<LibraryScenario> loadLibrary(const std::vector<std::filesystem::path>& files);

// Shard i of N (1-based): every N-th scenario in name order, so the shards are disjoint and cover
// the library whatever the order of the inputs.
std::vector<LibraryScenario> shardOf(std::vector<LibraryScenario> scenarios, int index, int count);
// The scenarios with any of `tags` (all when empty).
std::vector<LibraryScenario> withTags(const std::vector<LibraryScenario>& scenarios, const std::vector<std::string>& tags);

// The criteria an episode's result line (closedloop's results.jsonl) fails, by name.
std::vector<std::string> failedCriteria(const ScenarioCriteria& criteria, const nlohmann::json& episode);
// pass / fail / xfail / xpass from the failed criteria and the row's expected failure (or null).
std::string caseStatus(const std::vector<std::string>& failed, const ExpectedFailure* expected);

// Runs what results.jsonl lacks and writes the summaries and junit.xml; with a baseline also
// baseline_comparison.json and its section in summary.md (report.regressions counts them). Throws
// ConfigError for a malformed experiment or scenario (before anything runs).
RegressReport runRegress(const RegressOptions& options);

// occloop merge: the shard folders' results as one run's reports in `out` (summary.md/json,
// junit.xml, results.jsonl, scenarios/), equal to the unsharded run's. Throws ConfigError when a
// case appears in two folders or a folder is not a regression run.
RegressReport mergeRegressRuns(const std::vector<std::filesystem::path>& dirs, const std::filesystem::path& out);

// A baseline: the run's case lines without what changes from run to run (times, folders).
void writeRegressBaseline(const std::vector<nlohmann::json>& lines, const std::vector<std::string>& rows,
                          const std::filesystem::path& dir);

}  // namespace occloop
