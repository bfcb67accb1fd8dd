// occloop report DIR... --out SITE [--diff] [--title T]: the results browser, a static site over
// results folders of openloop / compare, closedloop, regress and sweep (any mix); opens from the
// file system (SITE/index.html), requests nothing from the network. --diff with two folders of the
// same experiment adds SITE/diff.html: what changed from the first to the second.

#include <fmt/format.h>

#include <iostream>

#include "apps/commands.hpp"
#include "sim/report/report_site.hpp"

namespace occloop::apps {
namespace {

struct ReportArgs {
  std::vector<std::string> dirs;
  std::string out = "results/site";
  bool diff = false;
  std::string title = "OccLoop results";
};

int runReport(const ReportArgs& args) {
  report::ReportOptions o;
  o.inputs.assign(args.dirs.begin(), args.dirs.end());
  o.out = args.out;
  o.diff = args.diff;
  o.title = args.title;
  const report::ReportSummary s = report::writeReportSite(o);
  std::cout << fmt::format("report: {} runs, {} pages ({} episodes), {} pictures and videos copied{}\n", s.runs, s.pages,
                           s.episodes, s.files, args.diff ? ", diff.html" : "");
  std::cout << "written: " << s.index.string() << " (open it in a browser; the folder can be moved)\n";
  return 0;
}

}  // namespace

Command addReportCommand(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* sub = app.add_subcommand(
      "report", "The results browser: a static site over results folders (open loop, closed loop, regress, sweep)");
  sub->add_option("dirs", args->dirs, "Results folders (of openloop, compare, closedloop, regress, sweep)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--out", args->out, "The site's folder (replaced when it holds an earlier site)")->capture_default_str();
  sub->add_flag("--diff", args->diff, "Two folders of the same experiment: also diff.html, what changed from the first to the second");
  sub->add_option("--title", args->title, "The overview's title")->capture_default_str();
  return {sub, [args] { return runReport(*args); }};
}

}  // namespace occloop::apps
