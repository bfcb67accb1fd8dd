#pragma once
// Comparing a regression run with a stored one (occloop regress --baseline DIR): per case
// (scenario, seed, row) in both, a regression is a case that newly fails (pass or xfail before;
// fail or error now), a new at-fault collision, or a drop of the score or the route completion
// beyond the tolerances; an improvement is the reverse. Cases in only one run are listed apart.
//
//   tolerances (configs/regress/tolerances.yaml):
//     score_drop: 0.1              # a score lower by more than this is a regression
//     route_completion_drop: 0.1
//     new_collision: true          # a new at-fault collision is a regression (whatever the score)

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/config/domain.hpp"

namespace occloop {

struct RegressTolerances {
  double score_drop = 0.1;
  double route_completion_drop = 0.1;
  bool new_collision = true;
  template <class A>
  void visit(A& a) {
    a("score_drop", score_drop, Domain::nonNegative());
    a("route_completion_drop", route_completion_drop, Domain::nonNegative());
    a("new_collision", new_collision);
  }
};

struct CaseChange {
  std::string scenario, row;
  std::uint64_t seed = 0;
  std::vector<std::string> what;  // e.g. "pass -> fail (no_at_fault_collision)", "score 0.86 -> 0.41"
};

struct BaselineComparison {
  std::vector<CaseChange> regressions, improvements;
  std::vector<std::string> only_now, only_before;  // "<scenario> seed <n> / <row>"
  std::string markdown() const;
  nlohmann::ordered_json json() const;
};

BaselineComparison compareWithBaseline(const std::vector<nlohmann::json>& now, const std::vector<nlohmann::json>& before,
                                       const RegressTolerances& tolerances);

// A number of a case line's metrics (0 where it is absent or not a number: NaN is written as null).
double regressMetric(const nlohmann::json& line, const char* key);

// The result lines of a regression folder: its results.jsonl's newest line per case, of the cases
// its summary.json lists (the folder's last run). Throws
// std::runtime_error naming the file when it is missing.
std::vector<nlohmann::json> regressionLines(const std::filesystem::path& dir);

}  // namespace occloop
