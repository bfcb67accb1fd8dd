#pragma once
// diff.html: what changed from run A to run B of the same experiment: the resolved configs' lines,
// every row's metrics (A, B, B - A), and the cases (samples, episodes, regression cases) whose
// result changed, largest change first.

#include <string>

#include "sim/report/results_run.hpp"

namespace occloop::report {

std::string diffPage(const ResultsRun& a, const ResultsRun& b);

}  // namespace occloop::report
