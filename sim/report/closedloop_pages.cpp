// The closed loop's and the regression's run pages: the summary, the scenario x row matrix
// coloured by score (and by status in a regression, nuBoard's overview) and one page per episode.

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "core/formats/file_io.hpp"
#include "core/formats/json_io.hpp"
#include "sim/report/episode_page.hpp"
#include "sim/report/html.hpp"
#include "sim/report/run_pages.hpp"

namespace occloop::report {
namespace fs = std::filesystem;
namespace {

// One cell of the matrix: the episodes of a (scenario, row), each with its page.
struct Cell {
  std::vector<const nlohmann::json*> lines;
  std::vector<std::string> pages;  // "" where the episode has no files
};
// scenario -> row -> cell, scenarios in the order of the results.
struct Matrix {
  std::vector<std::string> scenarios;
  std::map<std::string, std::map<std::string, Cell>> cells;
};

// A closed-loop line has its metrics at the top, a regression line under "metrics".
const nlohmann::json& metricsOf(const nlohmann::json& line) {
  const auto it = line.find("metrics");
  return it != line.end() && it->is_object() ? *it : line;
}

double lineScore(const nlohmann::json& line) { return numberIn(metricsOf(line), "score"); }

std::string statusCell(const Cell& c, const std::string& from, bool regression) {
  double sum = 0;
  std::map<std::string, int> statuses;
  bool at_fault = false;
  for (const auto* l : c.lines) {
    sum += lineScore(*l);
    if (regression) ++statuses[textOf(*l, "status").empty() ? "?" : textOf(*l, "status")];
    at_fault = at_fault || numberIn(metricsOf(*l), "collisions_at_fault") > 0;
  }
  const double mean = c.lines.empty() ? 0.0 : sum / static_cast<double>(c.lines.size());
  std::string text;
  for (const auto& [st, n] : statuses) text += (text.empty() ? "" : ", ") + (n > 1 ? fmt::format("{} {}", n, st) : st);
  text += fmt::format("{}{:.2f}{}", text.empty() ? "" : " ", mean, at_fault ? " ✗" : "");
  std::string links;
  for (std::size_t i = 0; i < c.pages.size(); ++i) {
    if (c.pages[i].empty()) continue;
    const std::string label = c.pages.size() == 1 ? text : fmt::format("seed {}", textOf(*c.lines[i], "seed"));
    links += link(SiteWriter::href(from, c.pages[i]), label);
  }
  if (c.pages.size() != 1 || links.empty()) links = escapeHtml(text) + links;
  const std::string worst = statuses.count("error") ? "error" : statuses.count("fail") ? "fail"
                          : statuses.count("xpass") ? "xpass" : statuses.count("xfail") ? "xfail" : "pass";
  const std::string style = regression ? fmt::format(" class=\"cell status-{}\"", worst)
                                       : fmt::format(" class=\"cell\" style=\"background:{}\"", scoreColour(mean));
  return fmt::format("<td{}>{}</td>", style, links);
}

// The summary row of that name, or an empty object.
const nlohmann::json& rowNamed(const nlohmann::json& summary_rows, const std::string& name) {
  static const nlohmann::json none = nlohmann::json::object();
  for (const auto& j : summary_rows) {
    if (textOf(j, "row") == name) return j;
  }
  return none;
}

// The matrix's last line: each row's mean score (with its interval where the summary has one).
std::string scoreFooter(const nlohmann::json& summary_rows, const std::vector<std::string>& rows) {
  std::string html = "<tr><th>mean score</th>";
  for (const auto& r : rows) {
    const nlohmann::json& row = rowNamed(summary_rows, r);
    const nlohmann::json score = row.value("score", row.value("mean_score", nlohmann::json()));
    const std::string ci = interval(row.value("score_ci", nlohmann::json()), 2);
    html += "<th>" + number(score) + (ci.empty() ? "" : "<br><span class=\"ci\">" + ci + "</span>") + "</th>";
  }
  return html + "</tr>\n";
}

std::string matrixHtml(const Matrix& m, const std::vector<std::string>& rows, const std::string& from, bool regression,
                       const nlohmann::json& summary_rows) {
  std::string html = "<table class=\"matrix\">\n<thead><tr><th>scenario</th>";
  for (const auto& r : rows) html += "<th>" + escapeHtml(r) + "</th>";
  html += "</tr></thead>\n<tbody>\n";
  for (const auto& sc : m.scenarios) {
    html += "<tr><td>" + escapeHtml(sc) + "</td>";
    for (const auto& r : rows) {
      const auto& byRow = m.cells.at(sc);
      const auto it = byRow.find(r);
      html += it == byRow.end() ? std::string("<td class=\"cell\">–</td>") : statusCell(it->second, from, regression);
    }
    html += "</tr>\n";
  }
  return html + scoreFooter(summary_rows, rows) + "</tbody>\n</table>\n<p class=\"note\">Cell: " +
         (regression ? std::string("status over the seeds and mean score; ") : std::string("score; ")) +
         "✗: an at-fault collision. Each cell links to its episode.</p>\n";
}

void addToMatrix(Matrix& m, const std::string& scenario, const std::string& row, const nlohmann::json& line, std::string page) {
  if (!m.cells.count(scenario)) m.scenarios.push_back(scenario);
  Cell& c = m.cells[scenario][row];
  c.lines.push_back(&line);
  c.pages.push_back(std::move(page));
}

// Writes the pages of `episodes`, each told of its siblings (the same episode and seed, other rows;
// in a regression each row's case has a folder of its own).
int writeEpisodes(SiteWriter& site, std::vector<EpisodeRef>& episodes) {
  std::map<std::string, std::vector<std::size_t>> byEpisode;
  for (std::size_t i = 0; i < episodes.size(); ++i) {
    const nlohmann::json& l = episodes[i].line;
    byEpisode[(textOf(l, "episode").empty() ? textOf(l, "scenario") : textOf(l, "episode")) + "@" + l.value("seed", nlohmann::json(0)).dump()].push_back(i);
  }
  for (auto& [_, members] : byEpisode) {
    for (std::size_t i : members) {
      for (std::size_t j : members) {
        if (i != j) episodes[i].siblings.emplace_back(textOf(episodes[j].line, "row"), episodes[j].page);
      }
    }
  }
  for (const auto& e : episodes) writeEpisodePage(site, e);
  return static_cast<int>(episodes.size());
}

// With --baseline: the cases that regressed or improved against it (baseline_comparison.json).
std::string baselineSection(const ResultsRun& run) {
  const fs::path file = run.dir / "baseline_comparison.json";
  if (!fs::is_regular_file(file)) return "";
  const nlohmann::json c = readJsonFile(file);
  std::string html = "<h2>Against the baseline</h2>\n";
  for (const char* what : {"regressions", "improvements"}) {
    const nlohmann::json list = c.value(what, nlohmann::json::array());
    Table t;
    t.head = {"scenario", "seed", "row", "what"};
    for (const auto& x : list) {
      t.rows.push_back({escapeHtml(textOf(x, "scenario")), number(x.value("seed", nlohmann::json())), escapeHtml(textOf(x, "row")),
                        "<span class=\"text\">" + escapeHtml(textOf(x, "what")) + "</span>"});
    }
    html += fmt::format("<h3>{} {}</h3>\n", list.size(), what) + (list.empty() ? "" : tableHtml(t));
  }
  return html;
}

}  // namespace

RunSections closedLoopSections(SiteWriter& site, const ResultsRun& run) {
  RunSections s;
  const std::string page = runPagePath(run);
  Matrix m;
  std::vector<EpisodeRef> episodes;
  for (const auto& line : run.lines) {
    const std::string row = textOf(line, "row"), scenario = (textOf(line, "scenario").empty() ? textOf(line, "episode") : textOf(line, "scenario"));
    const fs::path folder = episodeFolder(run.dir, line);
    std::string ep_page;
    if (!folder.empty() && fs::is_regular_file(folder / (fileSafeName(row) + ".jsonl"))) {
      ep_page = fmt::format("runs/{}/episodes/{}/{}.html", run.id, folder.filename().string(), fileSafeName(row));
      episodes.push_back({folder / fileSafeName(row), line, scenario + " / " + row, ep_page, page, {}});
    }
    addToMatrix(m, scenario, row, line, ep_page);
  }
  s.episodes = writeEpisodes(site, episodes);
  const std::vector<std::string> rows = run.rowNames();
  std::vector<ChartSeries> score = {{"score", {}, {}}, {"progress_ratio", {}, {}}};
  for (const auto& r : rows) {  // by name: the chart's categories are the rows
    const nlohmann::json& summary_row = rowNamed(run.summary, r);
    for (auto& series : score) {
      series.values.push_back(numberOf(summary_row.value(series.label, nlohmann::json())));
      series.intervals.push_back(intervalOf(summary_row.value(series.label + "_ci", nlohmann::json())));
    }
  }
  const std::string table = scalarTable(run.summary);
  s.body = "<h2>Summary</h2>\n<p class=\"note\">Mean over the episodes, 95% bootstrap interval beside it.</p>\n" + table +
           "<h2>Scenario x row</h2>\n" + matrixHtml(m, rows, page, false, run.summary) + "<div class=\"charts\">" +
           barChart("Score and progress by row", rows, score, "", true) + "</div>\n";
  if (fs::is_regular_file(run.dir / "comparison.json")) {
    const nlohmann::json c = readJsonFile(run.dir / "comparison.json");
    if (c.contains("paired")) s.body += "<h2>Paired differences</h2>\n" + scalarTable(c["paired"]);
    if (c.contains("open_vs_closed")) s.body += "<h2>Open-loop metrics ranked against the closed-loop score</h2>\n" + scalarTable(c["open_vs_closed"]);
  }
  s.overview = matrixHtml(m, rows, "index.html", false, run.summary);
  return s;
}

RunSections regressionSections(SiteWriter& site, const ResultsRun& run) {
  RunSections s;
  const std::string page = runPagePath(run);
  Matrix m;
  std::vector<EpisodeRef> episodes;
  for (const auto& line : run.lines) {
    const std::string row = textOf(line, "row"), scenario = textOf(line, "scenario");
    const fs::path rel = fs::path(textOf(line, "dir"));  // checked to stay inside the run when loaded
    const fs::path case_dir = run.dir / rel;
    const fs::path files = case_dir / "episodes" / scenario / fileSafeName(row);
    std::string ep_page;
    if (!rel.empty() && fs::is_regular_file(fs::path(files).concat(".jsonl")) && fs::is_regular_file(case_dir / "results.jsonl")) {
      const std::vector<nlohmann::json> own = readJsonLines(case_dir / "results.jsonl");
      nlohmann::json full = own.empty() ? line : own.front();
      full["status"] = textOf(line, "status");
      ep_page = "runs/" + run.id + "/" + rel.generic_string() + ".html";
      episodes.push_back({files, full, fmt::format("{} / {} (seed {})", scenario, row, textOf(line, "seed")), ep_page, page, {}});
    }
    addToMatrix(m, scenario, row, line, ep_page);
  }
  s.episodes = writeEpisodes(site, episodes);
  const std::vector<std::string> rows = run.rowNames();
  const nlohmann::json summary_rows = run.summary.value("rows", nlohmann::json::array());
  std::vector<ChartSeries> counts = {{"passed", {}, {}}, {"failed", {}, {}}, {"expected_failures", {}, {}},
                                     {"unexpected_passes", {}, {}}, {"errors", {}, {}}};
  for (const auto& r : rows) {
    const nlohmann::json& summary_row = rowNamed(summary_rows, r);
    for (auto& c : counts) c.values.push_back(numberOf(summary_row.value(c.label, nlohmann::json())));
  }
  const std::string table = scalarTable(summary_rows);
  s.body = fmt::format("<p>{} cases: {} passed, {} failed, {} expected failures, {} unexpected passes, {} errors.</p>\n",
                       textOf(run.summary, "cases"), textOf(run.summary, "passed"), textOf(run.summary, "failed"),
                       textOf(run.summary, "expected_failures"), textOf(run.summary, "unexpected_passes"),
                       textOf(run.summary, "errors")) +
           "<h2>Rows</h2>\n" + table + "<div class=\"charts\">" + barChart("Cases by status", rows, counts, "cases") + "</div>\n";
  if (const nlohmann::json paired = run.summary.value("paired", nlohmann::json()); paired.is_array() && !paired.empty()) {
    s.body += "<h2>Paired differences</h2>\n<p class=\"note\">Score, row - versus: per scenario the difference of the "
              "rows' means over its seeds; the mean over scenarios, 95% bootstrap interval over them.</p>\n" + scalarTable(paired);
  }
  s.body += "<h2>Scenario x row</h2>\n" + matrixHtml(m, rows, page, true, summary_rows);
  s.body += baselineSection(run);
  s.overview = matrixHtml(m, rows, "index.html", true, summary_rows);
  return s;
}

}  // namespace occloop::report
