#pragma once
// The paired comparisons an experiment reports (`paired: [{row: A, versus: B}, ...]`, either loop):
// which row is measured against which, e.g. each planner's occupancy row against its boxes.

#include <string>
#include <vector>

namespace occloop {

// One pair: the row labelled `row` against the row labelled `versus`.
struct RowPair {
  std::string row, versus;
  template <class A>
  void visit(A& a) {
    a.required("row", row);
    a.required("versus", versus);
  }
};

// Throws ConfigError naming `source` and the key 'paired' unless every label of `configured` is one
// of `labels` (the experiment's rows) and no row is paired with itself.
void checkPairs(const std::vector<RowPair>& configured, const std::vector<std::string>& labels, const std::string& source);

// The pairs of `configured` whose rows are both among `labels` (a run of some of the rows).
std::vector<RowPair> pairsAmong(const std::vector<RowPair>& configured, const std::vector<std::string>& labels);

// The pairs a run of the rows `labels` reports: those of `configured` whose rows both ran, or,
// where none is configured, every other row against the first.
std::vector<RowPair> reportedPairs(const std::vector<RowPair>& configured, const std::vector<std::string>& labels);

}  // namespace occloop
