#pragma once
// The pages of one results run in the site (runs/<id>/index.html and what hangs below it) and the
// fragment of it the site's overview shows. One writer per kind of run.

#include <string>

#include "sim/report/results_run.hpp"
#include "sim/report/site_writer.hpp"

namespace occloop::report {

// What a kind's writer gives the run page and the overview (index.html at the site's root).
struct RunSections {
  std::string body;      // the run page's body (tables, charts, pictures, links)
  std::string overview;  // the overview's fragment: links relative to the site's root
  int episodes = 0;      // episode pages written
};

std::string runPagePath(const ResultsRun& run);  // runs/<id>/index.html

RunSections openLoopSections(SiteWriter& site, const ResultsRun& run);
RunSections closedLoopSections(SiteWriter& site, const ResultsRun& run);
RunSections regressionSections(SiteWriter& site, const ResultsRun& run);
RunSections sweepSections(SiteWriter& site, const ResultsRun& run);

// Tables shared by the kinds. `rows`: summary rows (objects with "row").
// Scalar metrics, each with its "<name>_ci" interval under it where the row has one.
std::string scalarTable(const nlohmann::json& rows);
// Metrics at the 1, 2 and 3 s horizons (three-number arrays) with their intervals ("l2_m" -> "l2_ci").
// `horizons`: which of the three (0: 1 s, 1: 2 s, 2: 3 s).
std::string horizonTable(const nlohmann::json& rows, const std::vector<std::string>& metrics, double scale,
                         const std::vector<std::size_t>& horizons = {0, 1, 2});
// "<colour>" of a score in [0, 1]: red to green.
std::string scoreColour(double score);

}  // namespace occloop::report
