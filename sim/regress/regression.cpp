#include "sim/regress/regression.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include "core/config/config_paths.hpp"
#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/json_io.hpp"
#include "sim/closedloop/closed_loop_experiment.hpp"
#include "sim/pipeline/process_pool.hpp"
#include "sim/pipeline/results_log.hpp"
#include "sim/pipeline/run_info.hpp"
#include "sim/regress/regression_baseline.hpp"

namespace occloop {
namespace fs = std::filesystem;

std::vector<fs::path> scenarioFiles(const std::vector<fs::path>& inputs) {
  std::set<fs::path> files;
  for (const fs::path& in : inputs) {
    if (fs::is_directory(in)) {
      for (const auto& e : fs::directory_iterator(in)) {
        if (e.is_regular_file() && e.path().extension() == ".yaml") files.insert(fs::weakly_canonical(e.path()));
      }
    } else if (fs::is_regular_file(in)) {
      files.insert(fs::weakly_canonical(in));
    } else {
      throw ConfigError("regress: no such scenario file or folder: " + in.string());
    }
  }
  return {files.begin(), files.end()};
}

std::vector<LibraryScenario> loadLibrary(const std::vector<fs::path>& files) {
  std::vector<LibraryScenario> out;
  std::vector<std::string> errors;
  std::map<std::string, fs::path> names;
  for (const fs::path& f : files) {
    try {
      LibraryScenario s{f, loadScenario(f)};
      const auto [it, fresh] = names.emplace(s.config.name, f);
      if (!fresh) throw ConfigError(f.string() + ": name: '" + s.config.name + "' is taken by " + it->second.string());
      out.push_back(std::move(s));
    } catch (const ConfigError& e) {
      errors.push_back(e.what());
    }
  }
  if (!errors.empty()) {
    throw ConfigError(fmt::format("{} of {} scenario files are malformed:\n  {}", errors.size(), files.size(),
                                  fmt::join(errors, "\n  ")));
  }
  if (out.empty()) throw ConfigError("regress: no scenario files (*.yaml) given");
  return out;
}

std::vector<LibraryScenario> shardOf(std::vector<LibraryScenario> scenarios, int index, int count) {
  if (count < 1 || index < 1 || index > count) {
    throw ConfigError(fmt::format("regress: --shard {}/{}: give i/N with 1 <= i <= N", index, count));
  }
  std::sort(scenarios.begin(), scenarios.end(), [](const auto& a, const auto& b) { return a.config.name < b.config.name; });
  std::vector<LibraryScenario> out;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    if (static_cast<int>(i % count) == index - 1) out.push_back(scenarios[i]);
  }
  return out;
}

std::vector<LibraryScenario> withTags(const std::vector<LibraryScenario>& scenarios, const std::vector<std::string>& tags) {
  if (tags.empty()) return scenarios;
  std::vector<LibraryScenario> out;
  for (const auto& s : scenarios) {
    const auto& t = s.config.tags;
    if (std::any_of(tags.begin(), tags.end(), [&](const auto& w) { return std::find(t.begin(), t.end(), w) != t.end(); })) {
      out.push_back(s);
    }
  }
  return out;
}

std::vector<std::string> failedCriteria(const ScenarioCriteria& c, const nlohmann::json& e) {
  std::vector<std::string> failed;
  const auto number = [&](const char* key, double fallback) { return e.contains(key) && e[key].is_number() ? e[key].get<double>() : fallback; };
  if (c.no_at_fault_collision && number("collisions_at_fault", 0) > 0) failed.push_back("no_at_fault_collision");
  if (c.no_red_light_violation && number("red_light_violations", 0) > 0) failed.push_back("no_red_light_violation");
  if (c.drivable_compliant && !e.value("drivable_compliant", true)) failed.push_back("drivable_compliant");
  if (c.min_score > 0 && number("score", 0) < c.min_score) failed.push_back("min_score");
  if (c.min_route_completion > 0 && number("route_completion", 0) < c.min_route_completion) {
    failed.push_back("min_route_completion");
  }
  if (c.min_progress_ratio > 0 && number("progress_ratio", 0) < c.min_progress_ratio) failed.push_back("min_progress_ratio");
  if (c.max_deceleration > 0 && -number("min_lon_accel", 0) > c.max_deceleration) failed.push_back("max_deceleration");
  // No time to collision recorded: nothing came within the horizon.
  if (c.min_ttc_s > 0 && number("min_ttc_s", c.min_ttc_s) < c.min_ttc_s) failed.push_back("min_ttc_s");
  if (c.min_actor_share > 0 && number("actor_share", 0) < c.min_actor_share) failed.push_back("min_actor_share");
  return failed;
}

std::string caseStatus(const std::vector<std::string>& failed, const ExpectedFailure* expected) {
  if (failed.empty()) return expected ? "xpass" : "pass";
  if (!expected) return "fail";
  const auto& ok = expected->fails;
  const bool all_expected =
      std::all_of(failed.begin(), failed.end(), [&](const auto& f) { return std::find(ok.begin(), ok.end(), f) != ok.end(); });
  return all_expected ? "xfail" : "fail";
}

namespace {

// One case: a scenario with one seed, driven by one row.
struct RegressCase {
  const LibraryScenario* scenario = nullptr;
  std::uint64_t seed = 0;
  std::string row;
  std::string id;     // the episode id, closedloop's (<name>#<hash>@<seed>)
  fs::path dir;       // the child's results folder
};

std::vector<RegressCase> casesOf(const std::vector<LibraryScenario>& scenarios, const std::vector<std::string>& labels,
                                 const fs::path& out) {
  std::vector<RegressCase> cases;
  for (const auto& s : scenarios) {
    for (const std::uint64_t seed : s.config.seedList()) {
      ScenarioConfig seeded = s.config;
      seeded.seed = seed;
      for (const auto& row : labels) {
        cases.push_back({&s, seed, row, closedLoopEpisodeId(s.file, seeded, true),
                         out / "cases" / s.config.name / fmt::format("seed{}", seed) / fileSafeName(row)});
      }
    }
  }
  return cases;
}

// The last lines of a log, for an error's message.
std::string logTail(const fs::path& log, std::size_t lines) {
  std::ifstream in(log);
  std::vector<std::string> all;
  for (std::string l; std::getline(in, l);) all.push_back(l);
  const std::size_t from = all.size() > lines ? all.size() - lines : 0;
  return fmt::format("{}", fmt::join(all.begin() + static_cast<long>(from), all.end(), "\n"));
}

// The child's result line of the case, or null.
nlohmann::json episodeLineOf(const RegressCase& c) {
  nlohmann::json found;
  std::ifstream in(c.dir / "results.jsonl");
  for (std::string l; std::getline(in, l);) {
    const auto j = nlohmann::json::parse(l, nullptr, false);
    if (!j.is_discarded() && j.value("row", "") == c.row && j.value("episode", "") == c.id) found = j;
  }
  return found;
}

nlohmann::json caseLine(const RegressCase& c, const ChildOutcome& outcome, const fs::path& out) {
  const ScenarioConfig& sc = c.scenario->config;
  nlohmann::json line = {{"row", c.row}, {"case", c.id}, {"scenario", sc.name}, {"seed", c.seed}, {"tags", sc.tags},
                         {"dir", fs::relative(c.dir, out).string()}, {"log", fs::relative(c.dir / "log.txt", out).string()},
                         {"wall_s", outcome.wall_s}};
  const ExpectedFailure* expected = sc.expected(c.row);
  if (expected) line["expected"] = {{"fails", expected->fails}, {"reason", expected->reason}};
  const nlohmann::json episode = outcome.ok ? episodeLineOf(c) : nlohmann::json();
  if (episode.is_null()) {
    line["status"] = "error";
    line["message"] = outcome.ok ? std::string("the run wrote no result for this case")
                                 : outcome.describe() + "; the log ends:\n" + logTail(c.dir / "log.txt", 8);
    return line;
  }
  const std::vector<std::string> failed = failedCriteria(sc.criteria, episode);
  line["status"] = caseStatus(failed, expected);
  line["failed"] = failed;
  nlohmann::json metrics;
  for (const char* k : {"score", "route_completion", "progress_ratio", "collisions_at_fault", "at_fault_by_kind",
                        "at_fault_outside_box", "min_lon_accel", "min_ttc_s", "red_light_violations", "actor_share",
                        "end_reason"}) {
    if (episode.contains(k)) metrics[k] = episode[k];
  }
  line["metrics"] = metrics;
  return line;
}

std::vector<ChildJob> jobsOf(const std::vector<RegressCase>& todo, const RegressOptions& o) {
  std::vector<ChildJob> jobs;
  for (const RegressCase& c : todo) {
    fs::create_directories(c.dir);
    ChildJob j;
    j.argv = {o.program.string(), "closedloop", "--config", fs::absolute(o.config).string(), "--scenario",
              c.scenario->file.string(), "--row", c.row, "--seed", std::to_string(c.seed), "--out", c.dir.string(),
              // the rows of a scenario and seed share one expert run (cases/<scenario>/seed<N>/)
              "--expert-cache", c.dir.parent_path().string()};
    j.log = c.dir / "log.txt";
    j.timeout_s = o.timeout_s;
    jobs.push_back(std::move(j));
  }
  return jobs;
}

// The row labels of the experiment, with the fingerprint each case's result depends on.
std::map<std::string, std::string> rowFingerprints(const ClosedLoopExperimentConfig& cfg, const fs::path& config,
                                                   std::vector<std::string>& labels) {
  labels = rowLabels(cfg.rows, config.string());
  std::map<std::string, std::string> folders;  // a case's folder is the row's safe name
  for (const auto& l : labels) {
    const auto [it, fresh] = folders.emplace(fileSafeName(l), l);
    if (!fresh) {
      throw ConfigError(fmt::format("{}: rows '{}' and '{}' would share the case folder '{}'; rename one", config.string(),
                                    it->second, l, it->first));
    }
  }
  const std::string scoring = readFileText(resolveConfigPath(cfg.scoring, config.parent_path()));
  std::map<std::string, std::string> fingerprints;
  for (std::size_t r = 0; r < cfg.rows.size(); ++r) fingerprints[labels[r]] = closedLoopRowFingerprint(cfg.rows[r], cfg, scoring);
  return fingerprints;
}

void warnUnknownExpectedRows(const std::vector<LibraryScenario>& scenarios, const std::vector<std::string>& labels) {
  for (const auto& s : scenarios) {
    for (const auto& e : s.config.expect) {
      if (std::find(labels.begin(), labels.end(), e.row) == labels.end()) {
        std::cerr << fmt::format("regress: {}: expect names row '{}', which the experiment does not have (rows: {})\n",
                                 s.file.string(), e.row, fmt::join(labels, ", "));
      }
    }
  }
}

// The baseline comparison into baseline_comparison.json and summary.md; returns the regressions.
int compareAndReport(const std::vector<nlohmann::json>& lines, const RegressOptions& o, const std::vector<std::string>& rows,
                     const RegressPairing& pairing) {
  const RegressTolerances tol = o.tolerances.empty() ? RegressTolerances{} : loadYamlFile<RegressTolerances>(o.tolerances);
  const BaselineComparison cmp = compareWithBaseline(lines, regressionLines(o.baseline), tol);
  writeJsonFile(o.out / "baseline_comparison.json", cmp.json(), 1);
  writeFileAtomically(o.out / "summary.md", regressSummaryMarkdown(lines, rows, pairing) + "\n" + cmp.markdown());
  return static_cast<int>(cmp.regressions.size());
}

}  // namespace

RegressReport runRegress(const RegressOptions& o) {
  const auto cfg = loadYamlFile<ClosedLoopExperimentConfig>(o.config);
  std::vector<std::string> labels;
  const auto fingerprints = rowFingerprints(cfg, o.config, labels);
  checkPairs(cfg.paired, labels, o.config.string());
  const auto tagged = withTags(loadLibrary(scenarioFiles(o.inputs)), o.tags);
  if (tagged.empty()) throw ConfigError(fmt::format("regress: no scenario has any of the tags {}", fmt::join(o.tags, ", ")));
  const auto scenarios = shardOf(tagged, o.shard_index, o.shard_count);
  warnUnknownExpectedRows(scenarios, labels);
  fs::create_directories(o.out / "scenarios");
  writeRunInfo(o.out, "regress");
  for (const auto& s : scenarios) saveYamlFile(toYaml(s.config), o.out / "scenarios" / (s.config.name + ".resolved.yaml"));

  const std::vector<RegressCase> cases = casesOf(scenarios, labels, o.out);
  ResultsLog results(o.out / "results.jsonl", fingerprints, "case");
  std::set<std::pair<std::string, std::string>> finished_before;  // errors are retried
  for (const auto& l : results.lines()) {
    if (l.value("status", "") != "error") finished_before.insert({l.value("row", ""), l.value("case", "")});
  }
  std::vector<RegressCase> todo;
  for (const auto& c : cases) {
    if (!finished_before.count({c.row, c.id})) todo.push_back(c);
  }
  std::cout << fmt::format("regress: {} scenarios x {} rows = {} cases ({} to run, {} at a time)\n", scenarios.size(),
                           labels.size(), cases.size(), todo.size(), o.jobs)
            << std::flush;
  std::size_t finished = 0;
  runChildProcesses(jobsOf(todo, o), o.jobs, [&](std::size_t i, const ChildOutcome& outcome) {
    const nlohmann::json line = caseLine(todo[i], outcome, o.out);
    results.append(line);
    const auto& failed = line.value("failed", std::vector<std::string>{});
    std::cout << fmt::format("regress: [{}/{}] {} seed {} / {}: {}{} ({:.0f} s)\n", ++finished, todo.size(),
                             todo[i].scenario->config.name, todo[i].seed, todo[i].row, line["status"].get<std::string>(),
                             failed.empty() ? "" : fmt::format(" ({})", fmt::join(failed, ", ")), outcome.wall_s)
              << std::flush;
  });

  std::set<std::pair<std::string, std::string>> wanted;
  for (const auto& c : cases) wanted.insert({c.row, c.id});
  std::map<std::pair<std::string, std::string>, nlohmann::json> last;  // a retried case's newest line
  for (const auto& l : results.lines()) {
    const std::pair<std::string, std::string> key{l.value("row", ""), l.value("case", "")};
    if (wanted.count(key)) last[key] = l;
  }
  std::vector<nlohmann::json> lines;
  for (auto& [key, l] : last) lines.push_back(std::move(l));
  const RegressPairing pairing{cfg.paired, cfg.bootstrap, pairedBootstrapSeed(cfg.seed)};  // as the closed loop's
  RegressReport report = writeRegressReport(lines, labels, o.out, pairing);
  if (!o.baseline.empty()) report.regressions = compareAndReport(lines, o, labels, pairing);
  if (!o.update_baseline.empty()) writeRegressBaseline(lines, labels, o.update_baseline);
  return report;
}

RegressReport mergeRegressRuns(const std::vector<fs::path>& dirs, const fs::path& out) {
  std::vector<nlohmann::json> lines;
  std::vector<std::string> rows;
  RegressPairing pairing;  // the shards' (one experiment: the first's)
  std::set<std::tuple<std::string, std::uint64_t, std::string>> seen;
  for (const fs::path& d : dirs) {
    if (!fs::is_regular_file(d / "summary.json")) throw ConfigError("merge: " + d.string() + " is not a regression run (no summary.json)");
    const nlohmann::json summary = nlohmann::json::parse(readFileText(d / "summary.json"));
    if (d == dirs.front()) pairing = pairingOfSummary(summary);
    for (const auto& r : summary["rows"]) {
      const std::string row = r["row"].get<std::string>();
      if (std::find(rows.begin(), rows.end(), row) == rows.end()) rows.push_back(row);
    }
    for (auto& l : regressionLines(d)) {
      if (!seen.insert({l.value("scenario", ""), l.value("seed", 0ULL), l.value("row", "")}).second) {
        throw ConfigError(fmt::format("merge: {} seed {} / {} is in two of the folders", l.value("scenario", ""),
                                      l.value("seed", 0ULL), l.value("row", "")));
      }
      lines.push_back(std::move(l));
    }
    if (fs::is_directory(d / "scenarios")) {
      fs::create_directories(out / "scenarios");
      fs::copy(d / "scenarios", out / "scenarios", fs::copy_options::overwrite_existing | fs::copy_options::recursive);
    }
  }
  fs::create_directories(out);
  std::string text;
  for (const auto& l : lines) text += l.dump() + "\n";
  writeFileAtomically(out / "results.jsonl", text);
  return writeRegressReport(lines, rows, out, pairing);
}

void writeRegressBaseline(const std::vector<nlohmann::json>& lines, const std::vector<std::string>& rows, const fs::path& dir) {
  fs::create_directories(dir);
  std::string text;
  for (nlohmann::json l : lines) {
    for (const char* k : {"wall_s", "dir", "log", "fp"}) l.erase(k);
    text += l.dump() + "\n";
  }
  writeFileAtomically(dir / "results.jsonl", text);
  writeJsonFile(dir / "summary.json", regressSummaryJson(lines, rows), 1);
}

}  // namespace occloop
