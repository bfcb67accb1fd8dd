#pragma once
// A results folder as the results browser reads it: which command wrote it (from its files), its
// summary, its results lines, its resolved config and run info, and the runs inside it (a sweep's
// variants, an open loop's PDMS folder).

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace occloop::report {

enum class RunKind { OpenLoop, ClosedLoop, Regression, Sweep };
std::string runKindName(RunKind kind);  // "open loop", ...

struct ResultsRun {
  RunKind kind = RunKind::OpenLoop;
  std::filesystem::path dir;
  std::string title;                  // the folder's name (a child: parent / name)
  std::string id;                     // its folder in the site (runs/<id>/), set by the site
  nlohmann::json summary;             // summary.json (a sweep: sweep.json)
  std::vector<nlohmann::json> lines;  // results.jsonl (a sweep: none)
  int skipped_lines = 0;              // lines of results.jsonl left out: cut by an interruption, or no object
  std::string config_text;            // config.resolved.yaml (a sweep: sweep.resolved.yaml), or ""
  std::string run_info_text;          // run_info.yaml, or ""
  std::vector<ResultsRun> children;

  // The row labels in the order of the summary.
  std::vector<std::string> rowNames() const;
};

// Throws ConfigError naming the folder when it is not a results folder of open loop, closed loop,
// regression or sweep (and what it lacks), FormatError naming the file when a file is malformed.
ResultsRun loadResultsRun(const std::filesystem::path& dir);

}  // namespace occloop::report
