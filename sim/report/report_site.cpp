#include "sim/report/report_site.hpp"

#include <fmt/format.h>

#include <set>

#include <yaml-cpp/yaml.h>

#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "sim/report/diff_page.hpp"
#include "sim/report/html.hpp"
#include "sim/report/run_pages.hpp"

namespace occloop::report {
namespace fs = std::filesystem;

const std::vector<std::pair<std::string_view, std::string_view>>& embeddedFiles();  // generated: the site's assets

namespace {

constexpr const char* kSiteMarker = ".occloop-report";

void assignIds(std::vector<ResultsRun>& runs, std::set<std::string>& taken, const std::string& prefix) {
  for (auto& r : runs) {
    const std::string base = prefix + fileSafeName(r.dir.filename().empty() ? r.title : r.dir.filename().string());
    r.id = base;
    for (int n = 2; !taken.insert(r.id).second; ++n) r.id = fmt::format("{}_{}", base, n);
    assignIds(r.children, taken, r.id + "__");
  }
}

std::string textBlock(const std::string& title, const std::string& text) {
  if (text.empty()) return "";
  return "<details><summary>" + escapeHtml(title) + "</summary>\n<pre>" + escapeHtml(text) + "</pre>\n</details>\n";
}

std::string runInfoLine(const ResultsRun& run) {
  std::string line = escapeHtml(runKindName(run.kind)) + " · " + escapeHtml(fs::absolute(run.dir).lexically_normal().string());
  YAML::Node info;
  try {
    info = YAML::Load(run.run_info_text);
  } catch (const YAML::Exception&) {
    return line + " · run_info.yaml does not parse";
  }
  if (!info.IsMap()) return line;
  if (info["command"]) line += " · " + escapeHtml(info["command"].as<std::string>(""));
  if (info["git_commit"]) line += " · " + escapeHtml(info["git_commit"].as<std::string>("").substr(0, 10));
  if (info["git_dirty"] && info["git_dirty"].as<std::string>("") == "true") line += " (with uncommitted changes)";
  return line;
}

RunSections sectionsOf(SiteWriter& site, const ResultsRun& run) {
  switch (run.kind) {
    case RunKind::OpenLoop: return openLoopSections(site, run);
    case RunKind::ClosedLoop: return closedLoopSections(site, run);
    case RunKind::Regression: return regressionSections(site, run);
    case RunKind::Sweep: return sweepSections(site, run);
  }
  return {};
}

// The run's page and those below it; returns its overview fragment (with its children's).
std::string writeRun(SiteWriter& site, const ResultsRun& run, ReportSummary& summary) {
  const RunSections s = sectionsOf(site, run);
  summary.episodes += s.episodes;
  ++summary.runs;
  const std::string page = runPagePath(run);
  std::string body = "<p class=\"note\">" + runInfoLine(run) + "</p>\n";
  if (run.skipped_lines > 0) {
    body += fmt::format("<p class=\"note\">results.jsonl: {} lines left out (cut by an interruption, or not a JSON object).</p>\n",
                        run.skipped_lines);
  }
  std::string children_overview;
  if (!run.children.empty()) {
    body += "<h2>Runs inside</h2>\n<ul>\n";
    for (const auto& c : run.children) {
      body += "<li>" + link(SiteWriter::href(page, runPagePath(c)), c.title) + " (" + escapeHtml(runKindName(c.kind)) + ")</li>\n";
      children_overview += writeRun(site, c, summary);
    }
    body += "</ul>\n";
  }
  body += s.body + "<h2>Configuration and run info</h2>\n" + textBlock("config (resolved)", run.config_text) +
          textBlock("run_info.yaml", run.run_info_text);
  site.page(page, pageHtml(run.title, SiteWriter::rootFrom(page), escapeHtml(run.title), body));
  return fmt::format("<h2>{}</h2>\n<p class=\"note\">{}</p>\n{}", link(page, run.title), runInfoLine(run), s.overview) +
         children_overview;
}

constexpr const char* kPartialMarker = ".occloop-report-partial";

// The site's folder without a trailing separator ("site/" -> "site"), absolute.
fs::path siteFolder(const fs::path& out) {
  const fs::path a = fs::weakly_canonical(fs::absolute(out));
  return a.has_filename() ? a : a.parent_path();
}
fs::path partialFolder(const fs::path& site) { return site.parent_path() / (site.filename().string() + ".partial"); }

// `dir` may be replaced: absent, empty, or holding `marker` (what this command wrote there).
void requireReplaceable(const fs::path& dir, const char* marker, const std::string& what) {
  if (fs::exists(dir) && !(fs::is_directory(dir) && (fs::is_empty(dir) || fs::exists(dir / marker)))) {
    throw ConfigError("report --out: " + what + " " + dir.string() +
                      " exists and is not written by occloop report; remove it or give another folder");
  }
}

void checkOut(const ReportOptions& o) {
  if (o.inputs.empty()) throw ConfigError("report: give at least one results folder");
  if (o.diff && o.inputs.size() != 2) throw ConfigError(fmt::format("report --diff: give two results folders (got {})", o.inputs.size()));
  const fs::path site = siteFolder(o.out), partial = partialFolder(site);
  const auto inside = [](const fs::path& a, const fs::path& b) {  // a is b or below it
    const auto r = a.lexically_relative(b);
    return !r.empty() && *r.begin() != "..";
  };
  for (const auto& in : o.inputs) {
    const fs::path i = fs::weakly_canonical(fs::absolute(in));
    for (const fs::path& mine : {site, partial}) {
      if (inside(mine, i) || inside(i, mine)) {
        throw ConfigError(fmt::format("report --out {}: overlaps the results folder {}; write the site elsewhere", o.out.string(), in.string()));
      }
    }
  }
  requireReplaceable(site, kSiteMarker, "the site's folder");
  requireReplaceable(partial, kPartialMarker, "the folder the site is written into first,");
}

// The overview's first table: every run given, with its kind and size.
std::string runsTable(const std::vector<ResultsRun>& runs) {
  Table t;
  t.head = {"run", "kind", "rows", "results lines", "runs inside", "folder"};
  for (const auto& r : runs) {
    t.rows.push_back({link(runPagePath(r), r.title), escapeHtml(runKindName(r.kind)), std::to_string(r.rowNames().size()),
                      std::to_string(r.kind == RunKind::Sweep ? r.summary.size() : r.lines.size()), std::to_string(r.children.size()),
                      "<span class=\"text\">" + escapeHtml(fs::absolute(r.dir).lexically_normal().string()) + "</span>"});
  }
  return tableHtml(t);
}

}  // namespace

std::string runPagePath(const ResultsRun& run) { return "runs/" + run.id + "/index.html"; }

ReportSummary writeReportSite(const ReportOptions& o) {
  checkOut(o);
  std::vector<ResultsRun> runs;
  for (const auto& in : o.inputs) runs.push_back(loadResultsRun(in));
  if (o.diff && runs[0].kind != runs[1].kind) {
    throw ConfigError(fmt::format("report --diff: {} is a {} and {} a {} run: give two runs of the same experiment",
                                  o.inputs[0].string(), runKindName(runs[0].kind), o.inputs[1].string(), runKindName(runs[1].kind)));
  }
  std::set<std::string> taken;
  assignIds(runs, taken, "");
  const fs::path out = siteFolder(o.out), partial = partialFolder(out);
  fs::remove_all(partial);
  SiteWriter site(partial);
  site.write(kPartialMarker, "being written by occloop report\n");
  for (const auto& [name, bytes] : embeddedFiles()) site.write("assets/" + std::string(name), bytes);
  ReportSummary summary;
  std::string body = runsTable(runs);
  if (o.diff) body += "<p>" + link("diff.html", "What changed from " + runs[0].title + " to " + runs[1].title) + "</p>\n";
  for (const auto& r : runs) body += writeRun(site, r, summary);
  if (o.diff) site.page("diff.html", diffPage(runs[0], runs[1]));
  site.page("index.html", pageHtml(o.title, "", "", body));
  site.write(kSiteMarker, "written by occloop report\n");
  fs::remove(partial / kPartialMarker);
  fs::remove_all(out);
  fs::rename(partial, out);
  summary.pages = site.pages();
  summary.files = site.files();
  summary.index = out / "index.html";
  return summary;
}

}  // namespace occloop::report
