#pragma once
// occloop report: a static site over results folders of the open loop, the closed loop, the
// regression and the sweep (any mix), readable from the file system with nothing fetched: an
// overview (every run's table, the scenario x row matrices), a page per run (tables with
// intervals, charts, pictures, the resolved config and run info), a page per closed-loop episode,
// and with `diff` the changes between two runs of the same experiment, row by row and case by case.

#include <filesystem>
#include <string>
#include <vector>

namespace occloop::report {

struct ReportOptions {
  std::vector<std::filesystem::path> inputs;  // results folders
  std::filesystem::path out;                  // the site's folder: replaced whole when it holds an earlier site
  bool diff = false;                          // two inputs: also diff.html, B against A
  std::string title = "OccLoop results";
};

struct ReportSummary {
  int runs = 0;      // the inputs and the runs inside them
  int pages = 0;
  int episodes = 0;  // episode pages
  int files = 0;     // pictures and videos copied
  std::filesystem::path index;
};

// Throws ConfigError for bad options (an input that is not a results folder, --diff without two
// inputs of one kind, an --out that holds other files or overlaps an input) before writing
// anything; the site is written beside `out` and moved there when complete.
ReportSummary writeReportSite(const ReportOptions& options);

}  // namespace occloop::report
