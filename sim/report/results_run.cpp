#include "sim/report/results_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "core/config/yaml_config.hpp"  // ConfigError
#include "core/formats/file_io.hpp"
#include "core/formats/json_io.hpp"
#include "core/formats/format_error.hpp"
#include "sim/regress/current_cases.hpp"
#include "sim/report/html.hpp"  // textOf

namespace occloop::report {
namespace fs = std::filesystem;
namespace {

std::string textIfPresent(const fs::path& file) { return fs::is_regular_file(file) ? readFileText(file) : ""; }

// The kind from the files: a sweep has sweep.json, a regression junit.xml (or a summary with cases),
// the two loops' summaries name their rows' episodes or samples.
RunKind kindOf(const fs::path& dir, const nlohmann::json& summary, const std::vector<nlohmann::json>& lines) {
  if (fs::is_regular_file(dir / "junit.xml") || (summary.is_object() && summary.contains("cases"))) {
    return RunKind::Regression;
  }
  const nlohmann::json* first = summary.is_array() && !summary.empty() ? &summary[0] : (lines.empty() ? nullptr : &lines[0]);
  if (first && first->is_object()) {
    if (first->contains("episodes") || first->contains("episode")) return RunKind::ClosedLoop;
    if (first->contains("samples") || first->contains("sample")) return RunKind::OpenLoop;
  }
  throw FormatError((dir / "summary.json").string() +
                    ": neither an open-loop nor a closed-loop summary (no row with 'samples' or 'episodes')");
}

// A regression line's case folder ("dir") must stay inside the run: its pages are made from it.
void checkCaseFolders(const ResultsRun& run) {
  for (const auto& line : run.lines) {
    const std::string dir = textOf(line, "dir");
    for (const auto& part : fs::path(dir)) {
      if (!isSafeFileName(part.string())) {
        throw FormatError((run.dir / "results.jsonl").string() + ": case '" + textOf(line, "case") + "' has the folder '" + dir +
                          "', which leaves the run");
      }
    }
  }
}

// Summary rows must be objects (a row of a table); results lines that are not are left out as cut.
void checkShapes(ResultsRun& run, const fs::path& summary_file) {
  const nlohmann::json* rows = run.summary.is_array() ? &run.summary : nullptr;
  if (run.summary.is_object() && run.summary.contains("rows")) rows = &run.summary["rows"];
  if (run.summary.is_object() && !run.summary.contains("rows") && !run.summary.contains("cases")) rows = &run.summary;
  if (!rows || !rows->is_array()) throw FormatError(summary_file.string() + ": its rows are not a list");
  for (std::size_t i = 0; i < rows->size(); ++i) {
    if (!(*rows)[i].is_object()) throw FormatError(fmt::format("{}: row {} is not an object", summary_file.string(), i + 1));
  }
  const auto end = std::remove_if(run.lines.begin(), run.lines.end(), [](const nlohmann::json& l) { return !l.is_object(); });
  run.skipped_lines += static_cast<int>(run.lines.end() - end);
  run.lines.erase(end, run.lines.end());
}

void loadChildren(ResultsRun& run) {
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(run.dir)) {
    if (!e.is_directory()) continue;
    const bool variant = run.kind == RunKind::Sweep && fs::is_regular_file(e.path() / "summary.json");
    const bool pdms = run.kind == RunKind::OpenLoop && e.path().filename() == "pdms";
    if (variant || (pdms && fs::is_regular_file(e.path() / "summary.json"))) dirs.push_back(e.path());
  }
  std::sort(dirs.begin(), dirs.end());
  for (const auto& d : dirs) {
    ResultsRun child = loadResultsRun(d);
    child.title = run.title + " / " + d.filename().string();
    run.children.push_back(std::move(child));
  }
}

}  // namespace

std::string runKindName(RunKind kind) {
  switch (kind) {
    case RunKind::OpenLoop: return "open loop";
    case RunKind::ClosedLoop: return "closed loop";
    case RunKind::Regression: return "regression";
    case RunKind::Sweep: return "sweep";
  }
  return "";
}

std::vector<std::string> ResultsRun::rowNames() const {
  std::vector<std::string> names;
  std::set<std::string> seen;
  const auto add = [&](const nlohmann::json& j) {
    const std::string name = textOf(j, "row");
    if (!name.empty() && seen.insert(name).second) names.push_back(name);
  };
  const nlohmann::json& rows = summary.is_object() ? summary.value("rows", nlohmann::json::array()) : summary;
  if (rows.is_array()) std::for_each(rows.begin(), rows.end(), add);
  std::for_each(lines.begin(), lines.end(), add);
  return names;
}

ResultsRun loadResultsRun(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw ConfigError(dir.string() + ": no such results folder");
  ResultsRun run;
  run.dir = dir;
  run.title = fs::absolute(dir).lexically_normal().filename().string();
  if (run.title.empty()) run.title = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  run.run_info_text = textIfPresent(dir / "run_info.yaml");
  if (fs::is_regular_file(dir / "sweep.json")) {
    run.kind = RunKind::Sweep;
    run.summary = readJsonFile(dir / "sweep.json");
    checkShapes(run, dir / "sweep.json");
    run.config_text = textIfPresent(dir / "sweep.resolved.yaml");
  } else {
    if (!fs::is_regular_file(dir / "summary.json")) {
      throw ConfigError(dir.string() + ": not a results folder of openloop, closedloop, regress or sweep "
                        "(no summary.json or sweep.json; an unfinished run writes its summary at the end)");
    }
    run.summary = readJsonFile(dir / "summary.json");
    if (fs::is_regular_file(dir / "results.jsonl")) run.lines = readJsonLines(dir / "results.jsonl", &run.skipped_lines);
    checkShapes(run, dir / "summary.json");
    run.kind = kindOf(dir, run.summary, run.lines);
    if (run.kind == RunKind::Regression) {
      // As regress counts them: a reused folder's other lines left out, where summary.json names its cases.
      run.lines = currentCaseLines(run.lines, run.summary.contains("case_results") ? &run.summary : nullptr);
      checkCaseFolders(run);
    }
    run.config_text = textIfPresent(dir / "config.resolved.yaml");
  }
  loadChildren(run);
  return run;
}

}  // namespace occloop::report
