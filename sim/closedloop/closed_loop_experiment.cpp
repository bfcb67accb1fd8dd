#include "sim/closedloop/closed_loop_experiment.hpp"
#include "sim/closedloop/closed_loop_comparison.hpp"
#include "sim/closedloop/episode_bev.hpp"
#include "sim/closedloop/log_episode.hpp"
#include "sim/closedloop/open_loop_scenes.hpp"
#include "sim/closedloop/pdms_scorer.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <optional>
#include <random>
#include <set>
#include <sstream>

#include "core/config/config_paths.hpp"
#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/format_error.hpp"
#include "core/formats/json_io.hpp"
#include "core/log/log.hpp"
#include "core/math/hash.hpp"
#include "planning/planners/planner_config.hpp"
#include "sim/pipeline/results_log.hpp"
#include "sim/openloop/sample_builder.hpp"
#include "sim/pipeline/run_info.hpp"
#include "sim/sensors/observation_cameras.hpp"

namespace occloop {
namespace fs = std::filesystem;

namespace {

// Bumped whenever the loop or a metric changes, so that a resumed run does not mix old lines in.
constexpr int kEvaluationVersion = 4;  // 2: traffic lights, driving direction, non_reactive mode; 3: overlap voxelizer, traffic warm-up and route traffic; 4: driving direction by the route's lanes (SUMO) and on logs, the logged start acceleration, EPDMS

struct LoadedScenario {
  fs::path file;
  ScenarioConfig config;
  std::string episode;  // <name>#<hash of the file>: an edited scenario is a new episode
};

// A scenario with a list of seeds is an episode per seed (each named with its seed); run with
// another seed (`seed`), that one episode.
std::vector<LoadedScenario> loadedScenarios(const fs::path& file, const std::optional<std::uint64_t>& seed) {
  LoadedScenario l{file, loadScenario(file), ""};
  const bool seeded = seed || !l.config.seeds.empty();
  const std::vector<std::uint64_t> seeds = seed ? std::vector<std::uint64_t>{*seed} : l.config.seedList();
  std::vector<LoadedScenario> out;
  for (const std::uint64_t s : seeds) {
    l.config.seed = s;
    l.episode = closedLoopEpisodeId(file, l.config, seeded);
    out.push_back(l);
  }
  return out;
}

std::vector<LoadedScenario> loadScenarios(const ClosedLoopExperimentConfig& cfg, const fs::path& config_file,
                                          const ClosedLoopSelection& sel) {
  std::vector<LoadedScenario> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < cfg.scenarios.size(); ++i) {
    const fs::path file = referencedFile(config_file, fmt::format("scenarios[{}]", i), cfg.scenarios[i]);
    if (!sel.scenario.empty() && fs::weakly_canonical(file) != fs::weakly_canonical(sel.scenario)) continue;
    std::vector<LoadedScenario> seeded = loadedScenarios(file, sel.seed);
    const std::string& name = seeded.front().config.name;
    if (!names.insert(name).second) throw ConfigError(file.string() + ": a second scenario named '" + name + "'");
    for (LoadedScenario& l : seeded) out.push_back(std::move(l));
  }
  if (!sel.scenario.empty() && out.empty()) {
    out = loadedScenarios(sel.scenario, sel.seed);  // a scenario file outside the experiment's list runs on its own
  }
  if (out.empty()) throw ConfigError("closedloop: the experiment lists no scenarios (give `scenarios` or --scenario)");
  return out;
}

nlohmann::json collisionJson(const Collision& c) {
  return {{"t", c.t}, {"object", c.object}, {"kind", toString(c.kind)}, {"at_fault", c.at_fault},
          {"inside_box", c.inside_box}, {"ego_speed", c.ego_speed}};
}

// What a summary knows of an episode: the scenario (or log window) it ran and its id in results.jsonl.
struct EpisodeKey {
  std::string name, episode;
  std::uint64_t seed = 0;
  std::string folder;  // episodes/<folder>/: the series and pictures
  bool one_of_seeds = false;  // the scenario runs several seeds: its tables name the seed
  std::string title() const { return one_of_seeds ? fmt::format("{}@{}", name, seed) : name; }
};

nlohmann::json episodeLine(const std::string& row, const EpisodeKey& sc, const EpisodeResult& r) {
  const EpisodeMetrics& m = r.metrics;
  nlohmann::json j = {{"row", row}, {"scenario", sc.name}, {"episode", sc.episode}, {"seed", sc.seed},
                      {"end_reason", r.end_reason},
                      {"steps", r.steps.size()}, {"score", m.score}, {"multipliers", m.multipliers},
                      {"subscores", m.subscores}, {"collisions_at_fault", m.collisions_at_fault},
                      {"collisions_not_at_fault", m.collisions_not_at_fault}, {"at_fault_by_kind", m.at_fault_by_kind},
                      {"at_fault_outside_box", m.at_fault_outside_box}, {"progress_m", m.progress_m},
                      {"expert_progress_m", m.expert_progress_m}, {"progress_ratio", m.progress_ratio},
                      {"route_completion", m.route_completion}, {"drivable_compliant", m.drivable_compliant},
                      {"speed_limit_score", m.speed_limit_score}, {"comfortable", m.comfortable},
                      {"max_abs_jerk", m.max_abs_jerk}, {"min_lon_accel", m.min_lon_accel},
                      {"max_lon_accel", m.max_lon_accel},
                      {"red_light_violations", m.red_light_violations}, {"max_wrong_way_m", m.max_wrong_way_m},
                      {"actor_share", m.actor_share}};
  if (std::isfinite(m.min_ttc_s)) j["min_ttc_s"] = m.min_ttc_s;
  j["collisions"] = nlohmann::json::array();
  for (const auto& c : r.collisions) j["collisions"].push_back(collisionJson(c));
  return j;
}

// The loop's parameters for a scenario: its own `visibility` (an occlusion scenario) replaces the
// experiment's, its sensor rig relative to the scenario file (or the project).
ClosedLoopParams scenarioParams(const ClosedLoopParams& params, const LoadedScenario& sc) {
  ClosedLoopParams p = params;
  if (sc.config.visibility) {
    p.visibility = *sc.config.visibility;
    p.visibility.sensor_rig = resolveConfigPath(p.visibility.sensor_rig, sc.file.parent_path()).string();
  }
  return p;
}

// Why each row cannot run here (empty: it can): its stack's reason, or the camera rig's where the
// row's source reads cameras (params.camera_rig, resolved beside the experiment, is made absolute).
std::vector<std::string> rowsMissing(const std::vector<PlanningStack>& stacks, ClosedLoopParams& params, const fs::path& dir) {
  std::vector<std::string> missing;
  std::optional<SensorRig> rig;
  for (const auto& stack : stacks) {
    missing.push_back(stack.missing());
    const auto request = stack.readsCameras();
    if (!missing.back().empty() || !request) continue;
    if (!rig) {
      params.camera_rig = resolveConfigPath(params.camera_rig, dir).string();
      rig = SensorRig::load(params.camera_rig);
    }
    missing.back() = cameraRequestProblem(*rig, *request);
  }
  return missing;
}

}  // namespace

std::string closedLoopEpisodeId(const fs::path& file, const ScenarioConfig& config, bool with_seed) {
  std::string id = fmt::format("{}#{:08x}", config.name, fnv1a64(readFileText(file)) & 0xffffffffULL);
  if (with_seed) id += fmt::format("@{}", config.seed);
  return id;
}

std::string closedLoopRowFingerprint(const RowConfig& row, const ClosedLoopExperimentConfig& cfg,
                                     const std::string& scoring_text) {
  std::string text = emitYaml(toYaml(row)) + "\n" + emitYaml(toYaml(cfg.params)) + "\n" + scoring_text + "\n" +
                     std::to_string(kEvaluationVersion) + "\n";
  text += plannerFingerprintText(row.pipeline.planner) + sourceFileStamp(row.pipeline);
  return fmt::format("{:016x}", fnv1a64(text));
}

namespace {

// EPDMS (lines of PDMS on logs): its mean with an interval over scenes, each term's mean.
void summarizeEpdms(const std::string& label, const std::vector<nlohmann::json>& lines, const std::set<std::string>& wanted,
                    const ClosedLoopExperimentConfig& cfg, ClosedLoopSummaryRow& row) {
  std::map<std::string, std::vector<double>> score;  // by scenario
  std::map<std::string, std::pair<double, int>> terms;
  for (const auto& j : lines) {
    if (j["row"] != label || !wanted.count(j["episode"].get<std::string>()) || !j.contains("epdms")) continue;
    score[j["scenario"].get<std::string>()].push_back(j["epdms"]["score"]);
    for (const char* t : {"nc", "dac", "ddc", "ep", "ttc", "lk", "hc", "ec"}) {
      if (j["epdms"][t].is_number()) terms[t].first += j["epdms"][t].get<double>(), ++terms[t].second;
    }
  }
  if (score.empty()) return;
  row.epdms = bootstrapMean(score, cfg.bootstrap, cfg.seed + 7);
  for (const auto& [t, sum] : terms) row.epdms_terms[t] = sum.first / sum.second;
}

ClosedLoopSummaryRow summarizeRow(const std::string& label, const std::vector<nlohmann::json>& lines,
                                  const std::set<std::string>& wanted, const std::string& missing,
                                  const ClosedLoopExperimentConfig& cfg) {
  ClosedLoopSummaryRow row;
  row.name = label;
  std::map<std::string, std::vector<double>> score, progress, completion;  // by scenario
  for (const char* k : {"vehicle", "vru", "static"}) row.at_fault_by_kind[k] = 0;
  for (const auto& j : lines) {
    if (j["row"] != label || !wanted.count(j["episode"].get<std::string>())) continue;
    ++row.episodes;
    const std::string sc = j["scenario"];
    score[sc].push_back(j["score"]);
    progress[sc].push_back(j["progress_ratio"]);
    completion[sc].push_back(j["route_completion"]);
    if (j["collisions_at_fault"].get<int>() > 0) {
      ++row.at_fault_episodes;
      row.failed.push_back(sc);
    }
    row.at_fault_outside_box += j["at_fault_outside_box"].get<int>();
    for (const auto& [kind, n] : j["at_fault_by_kind"].items()) row.at_fault_by_kind[kind] += n.get<int>();
  }
  if (row.episodes == 0) row.missing = missing.empty() ? "no episode" : missing;
  summarizeEpdms(label, lines, wanted, cfg, row);
  row.score = bootstrapMean(score, cfg.bootstrap, cfg.seed);
  row.progress_ratio = bootstrapMean(progress, cfg.bootstrap, cfg.seed + 1);
  row.route_completion = bootstrapMean(completion, cfg.bootstrap, cfg.seed + 2);
  return row;
}

nlohmann::ordered_json summaryJson(const std::vector<ClosedLoopSummaryRow>& rows) {
  nlohmann::ordered_json js = nlohmann::ordered_json::array();
  for (const auto& r : rows) {
    js.push_back({{"row", r.name}, {"episodes", r.episodes}, {"score", r.score.mean}, {"score_ci", r.score.ci},
                  {"progress_ratio", r.progress_ratio.mean}, {"progress_ratio_ci", r.progress_ratio.ci},
                  {"route_completion", r.route_completion.mean}, {"at_fault_episodes", r.at_fault_episodes},
                  {"at_fault_outside_box", r.at_fault_outside_box}, {"at_fault_by_kind", r.at_fault_by_kind},
                  {"failed", r.failed}, {"missing", r.missing}});
    if (r.epdms) {
      js.back()["epdms"] = r.epdms->mean;
      js.back()["epdms_ci"] = r.epdms->ci;
      js.back()["epdms_terms"] = r.epdms_terms;
    }
  }
  return js;
}

// Paired differences against the first row and, where an open-loop summary is given, the rank
// agreement of the two loops: comparison.json, and the markdown for summary.md.
// Per row and scenario, the mean score of results lines (of the `wanted` episodes; all when empty).
using ScoresByScenario = std::map<std::string, std::map<std::string, double>>;
ScoresByScenario scoresByScenario(const std::vector<nlohmann::json>& lines, const std::set<std::string>& wanted) {
  std::map<std::string, std::map<std::string, std::vector<double>>> all;
  for (const auto& j : lines) {
    if (!j.is_object() || !j.contains("score") || !j["score"].is_number()) continue;
    if (!wanted.empty() && !wanted.count(j.value("episode", ""))) continue;
    all[j.value("row", "")][j.value("scenario", "")].push_back(j["score"].get<double>());
  }
  ScoresByScenario out;
  for (const auto& [row, by] : all) {
    for (const auto& [sc, v] : by) {
      double sum = 0;
      for (double x : v) sum += x;
      out[row][sc] = sum / static_cast<double>(v.size());
    }
  }
  return out;
}

// Spearman's rho of two runs' row means over `scenarios`, and its 95% interval from resampling
// the scenarios (`resamples` draws seeded by `seed`).
IntervalEstimate rankAgreementOverScenarios(const ScoresByScenario& a, const ScoresByScenario& b,
                                            const std::vector<std::string>& rows, const std::vector<std::string>& scenarios,
                                            int resamples, std::uint64_t seed) {
  const auto rho = [&](const std::vector<std::size_t>& draw) {
    std::vector<double> x, y;
    for (const auto& r : rows) {
      double sa = 0, sb = 0;
      for (std::size_t i : draw) sa += a.at(r).at(scenarios[i]), sb += b.at(r).at(scenarios[i]);
      x.push_back(sa), y.push_back(sb);
    }
    return spearmanRho(x, y);
  };
  std::vector<std::size_t> all(scenarios.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  IntervalEstimate e{rho(all), {NAN, NAN}};
  if (scenarios.size() < 2 || resamples <= 0) return e;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, scenarios.size() - 1);
  std::vector<double> draws;
  for (int k = 0; k < resamples; ++k) {
    std::vector<std::size_t> d(scenarios.size());
    for (auto& i : d) i = pick(rng);
    if (const double r = rho(d); std::isfinite(r)) draws.push_back(r);
  }
  if (draws.empty()) return e;
  std::sort(draws.begin(), draws.end());
  const auto at = [&](double q) { return draws[static_cast<std::size_t>(std::lround(q * static_cast<double>(draws.size() - 1)))]; };
  e.ci = {at(0.025), at(0.975)};
  return e;
}

// The rank agreement of this run's row scores with another closed-loop run's (its summary.json and
// the results.jsonl beside it) over the rows both scored, with an interval from resampling the
// scenarios both ran where the other run's results are there: into js["versus_closed_loop"], and
// the markdown of it.
std::string rankAgainst(const fs::path& other_file, const nlohmann::json& other,
                        const std::vector<ClosedLoopSummaryRow>& summary, const std::vector<nlohmann::json>& lines,
                        const std::set<std::string>& wanted, const ClosedLoopExperimentConfig& cfg,
                        nlohmann::ordered_json& js) {
  std::vector<std::string> rows;
  std::vector<double> mine, theirs;
  for (const auto& r : summary) {
    if (r.episodes == 0) continue;
    for (const auto& o : other) {
      if (!o.is_object() || o.value("row", "") != r.name || o.value("episodes", 0) == 0 || !o.contains("score") ||
          !o["score"].is_number()) {
        continue;
      }
      rows.push_back(r.name);
      mine.push_back(r.score.mean);
      theirs.push_back(o["score"].get<double>());
    }
  }
  const double rho = spearmanRho(mine, theirs), tau = kendallTauB(mine, theirs);
  js["versus_closed_loop"] = {{"summary", other_file.string()}, {"rows", rows}, {"spearman", rho}, {"kendall_tau_b", tau}};
  std::string interval;
  const fs::path other_lines_file = other_file.parent_path() / "results.jsonl";
  if (fs::is_regular_file(other_lines_file) && rows.size() >= 2) {
    const std::vector<nlohmann::json> other_lines = readJsonLines(other_lines_file);  // read only: not this run's folder
    const ScoresByScenario a = scoresByScenario(lines, wanted), b = scoresByScenario(other_lines, {});
    std::vector<std::string> scenarios;  // run by every row in both
    for (const auto& [sc, v] : a.at(rows.front())) {
      bool everywhere = true;
      for (const auto& r : rows) everywhere = everywhere && a.count(r) && a.at(r).count(sc) && b.count(r) && b.at(r).count(sc);
      if (everywhere) scenarios.push_back(sc);
    }
    if (!scenarios.empty()) {
      const IntervalEstimate e = rankAgreementOverScenarios(a, b, rows, scenarios, cfg.bootstrap, cfg.seed + 5);
      js["versus_closed_loop"]["spearman_over_scenarios"] = e.mean;
      js["versus_closed_loop"]["spearman_over_scenarios_ci"] = e.ci;
      js["versus_closed_loop"]["scenarios"] = scenarios.size();
      interval = fmt::format(" Over the {} scenarios both ran, Spearman {:.2f} [{:.2f}, {:.2f}] (95% interval from resampling "
                             "the scenarios).", scenarios.size(), e.mean, e.ci[0], e.ci[1]);
    }
  }
  return fmt::format("\n## Against another closed-loop run\n\nRank agreement of this run's scores with those of {} over the "
                     "{} rows both scored ({}): Spearman {:.2f}, Kendall tau-b {:.2f}.{}\n",
                     other_file.string(), rows.size(), fmt::join(rows, ", "), rho, tau, interval);
}

// The runs a comparison reads, each read once: the open loop's summary and the results.jsonl beside
// it (where there), another closed-loop run's summary (--rank-against); read only, other folders.
struct ComparedRuns {
  fs::path open, other;                     // empty: none
  nlohmann::json open_summary, other_summary;  // null without
  std::vector<nlohmann::json> open_lines;   // empty where the open loop's folder has none
};

ComparedRuns readComparedRuns(const ClosedLoopExperimentConfig& cfg, const fs::path& dir, const ClosedLoopSelection& sel) {
  ComparedRuns c;
  c.open = !sel.open_loop_summary.empty() ? fs::path(sel.open_loop_summary)
           : cfg.open_loop_summary.empty() ? fs::path() : besideConfigOrGiven(dir, cfg.open_loop_summary);
  if (!c.open.empty()) {
    if (!fs::is_regular_file(c.open)) throw std::runtime_error("closedloop: no open-loop summary at " + c.open.string());
    c.open_summary = readJsonFile(c.open);
    const fs::path lines = c.open.parent_path() / "results.jsonl";
    if (fs::is_regular_file(lines)) c.open_lines = readJsonLines(lines);
  }
  c.other = sel.rank_against;
  if (!c.other.empty()) {
    if (!fs::is_regular_file(c.other)) throw std::runtime_error("closedloop: no closed-loop summary at " + c.other.string());
    c.other_summary = readJsonFile(c.other);
    if (!c.other_summary.is_array()) {
      throw FormatError(c.other.string() + ": not a closed-loop summary.json (an array of rows)");
    }
  }
  return c;
}

// Where the open loop's results.jsonl (beside its summary) holds the scenes this run drove (the
// closed loop on the same logs), each rank's Spearman over those scenes with an interval from
// resampling them.
void addOpenRankIntervals(std::vector<RankAgreement>& ranks, const std::vector<nlohmann::json>& open_lines,
                          const std::vector<nlohmann::json>& lines, const std::set<std::string>& wanted,
                          const ClosedLoopExperimentConfig& cfg) {
  if (open_lines.empty()) return;
  const ScoresByScenario closed = scoresByScenario(lines, wanted);
  std::set<std::string> open_scenes;
  for (const auto& j : open_lines) open_scenes.insert(j.value("scene", ""));
  for (auto& rank : ranks) {
    if (rank.rows.size() < 2 || !closed.count(rank.rows.front())) continue;
    int shared = 0;  // a closed loop elsewhere (SUMO's scenarios) shares no scene: nothing to resample
    for (const auto& [scenario, v] : closed.at(rank.rows.front())) shared += static_cast<int>(open_scenes.count(scenario));
    if (shared < 2) continue;
    ScoresByScenario open = openLoopMetricByScene(open_lines, rank.rows, rank.open_metric);
    std::vector<std::string> scenes;  // driven by every row in both loops
    for (const auto& [scene, v] : open.at(rank.rows.front())) {
      bool everywhere = true;
      for (const auto& row : rank.rows) {
        everywhere = everywhere && closed.count(row) && closed.at(row).count(scene) && std::isfinite(open.at(row).at(scene));
      }
      if (everywhere) scenes.push_back(scene);
    }
    for (auto& [row, by_scene] : open) {
      for (auto& [scene, v] : by_scene) v = -v;  // lower is better in the open loop
    }
    if (scenes.size() < 2) continue;
    rank.scenes = static_cast<int>(scenes.size());
    rank.spearman_over_scenes = rankAgreementOverScenarios(open, closed, rank.rows, scenes, cfg.bootstrap, cfg.seed + 6);
  }
}

// Each row's open-loop metrics, this run's score and the --rank-against run's score in one table
// (and comparison.json's "measurements"); nothing without an open-loop summary or another run.
std::string joinedTable(const ClosedLoopExperimentConfig& cfg, const ClosedLoopSelection& sel, const ComparedRuns& runs,
                        const std::vector<ClosedLoopSummaryRow>& summary, const std::vector<nlohmann::json>& lines,
                        const std::set<std::string>& wanted, nlohmann::ordered_json& js) {
  if (runs.open.empty() && runs.other.empty()) return "";
  std::vector<std::pair<std::string, std::optional<IntervalEstimate>>> scores;
  for (const auto& r : summary) scores.emplace_back(r.name, r.episodes > 0 ? std::optional(r.score) : std::nullopt);
  auto rows = joinMeasurements(scores, runs.open_summary, runs.other_summary);
  if (!runs.open_lines.empty()) addScoresOnOpenSamples(rows, lines, wanted, runs.open_lines);
  js["measurements"] = joinedJson(rows);
  const bool pdms = !sel.dataroot.empty() && cfg.logs.mode == "pdms";
  return joinedMarkdown(rows, pdms ? "PDMS (this run)" : "closed-loop score (this run)",
                        "score in " + runs.other.parent_path().string(), !runs.open.empty(), !runs.other.empty()) +
         "\n";
}

std::string writeComparison(const ClosedLoopExperimentConfig& cfg, const fs::path& dir, const ClosedLoopSelection& sel,
                            const std::vector<std::string>& labels, const std::vector<nlohmann::json>& lines,
                            const std::set<std::string>& wanted, const std::vector<ClosedLoopSummaryRow>& summary,
                            const fs::path& out) {
  const auto paired = pairedDifferences(lines, reportedPairs(cfg.paired, labels), wanted, cfg.bootstrap,
                                        pairedBootstrapSeed(cfg.seed));
  std::vector<RankAgreement> ranks;
  const ComparedRuns runs = readComparedRuns(cfg, dir, sel);
  if (!runs.open.empty()) {
    std::vector<std::pair<std::string, double>> scores;
    for (const auto& r : summary) scores.emplace_back(r.name, r.episodes > 0 ? r.score.mean : NAN);
    ranks = openClosedAgreement(runs.open_summary, scores);
    addOpenRankIntervals(ranks, runs.open_lines, lines, wanted, cfg);
  }
  nlohmann::ordered_json js = {{"paired", nlohmann::ordered_json::array()}, {"open_vs_closed", nlohmann::ordered_json::array()}};
  for (const auto& p : paired) {
    js["paired"].push_back({{"row", p.row}, {"versus", p.versus}, {"scenarios", p.scenarios},
                            {"score_difference", p.score.mean}, {"score_difference_ci", p.score.ci}});
  }
  for (const auto& r : ranks) {
    js["open_vs_closed"].push_back({{"open_metric", r.open_metric}, {"rows", r.rows}, {"spearman", r.spearman}, {"kendall_tau_b", r.kendall}});
    if (r.scenes > 0) {
      js["open_vs_closed"].back()["scenes"] = r.scenes;
      js["open_vs_closed"].back()["spearman_over_scenes"] = r.spearman_over_scenes.mean;
      js["open_vs_closed"].back()["spearman_over_scenes_ci"] = r.spearman_over_scenes.ci;
    }
  }
  if (!runs.open.empty()) js["open_loop_summary"] = runs.open.string();
  std::string versus;
  if (!runs.other.empty()) versus = rankAgainst(runs.other, runs.other_summary, summary, lines, wanted, cfg, js);
  const std::string joined = joinedTable(cfg, sel, runs, summary, lines, wanted, js);
  writeJsonFile(out / "comparison.json", js, 1);
  return joined + comparisonMarkdown(paired, ranks) + versus;
}

// Per scenario and row, the share of steps with an actor near the ego: does the traffic come?
std::string trafficMarkdown(const std::vector<EpisodeKey>& scenarios, const std::vector<std::string>& labels,
                            const std::vector<nlohmann::json>& lines, double near_m) {
  std::string md = fmt::format("\n## Traffic near the ego\n\nShare of the steps with an actor within {:g} m of the ego.\n\n"
                               "| scenario |", near_m);
  for (const auto& label : labels) md += " " + label + " |";
  md += "\n|---|";
  for (std::size_t i = 0; i < labels.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& sc : scenarios) {
    md += "| " + sc.title() + " |";
    for (const auto& label : labels) {
      std::string cell = " - |";
      for (const auto& j : lines) {
        if (j.value("row", "") == label && j.value("episode", "") == sc.episode && j.contains("actor_share")) {
          cell = fmt::format(" {:.2f} |", j["actor_share"].get<double>());
        }
      }
      md += cell;
    }
    md += "\n";
  }
  return md;
}

// The episodes' pictures, by scenario (links relative to the results folder).
std::string episodesMarkdown(const std::vector<EpisodeKey>& scenarios, const std::vector<std::string>& labels,
                             const fs::path& out) {
  std::string md = "\n## Episodes\n";
  for (const auto& sc : scenarios) {
    md += "\n### " + sc.title() + "\n\n";
    for (const auto& label : labels) {
      const std::string stem = "episodes/" + sc.folder + "/" + fileSafeName(label);
      if (!fs::exists(out / (stem + ".bev.png"))) continue;
      md += fmt::format("{}: [plots]({}.png){}\n\n![{} / {}]({}.bev.png)\n\n", label, stem,
                        fs::exists(out / (stem + ".mp4")) ? fmt::format(", [video]({}.mp4)", stem) : "", sc.title(),
                        label, stem);
    }
  }
  return md;
}

}  // namespace

std::string closedLoopSummaryMarkdown(const std::vector<ClosedLoopSummaryRow>& rows) {
  std::string md =
      "| row | episodes | score | progress vs expert | route completion | at-fault collisions (episodes) | "
      "vehicle / VRU / static | outside the box | failed scenarios |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    if (r.episodes == 0) {
      md += fmt::format("| {} | missing: {} ||||||||\n", r.name, r.missing);
      continue;
    }
    md += fmt::format("| {} | {} | {:.3f} [{:.3f}, {:.3f}] | {:.2f} [{:.2f}, {:.2f}] | {:.2f} | {} | {} / {} / {} | {} | {} |\n",
                      r.name, r.episodes, r.score.mean, r.score.ci[0], r.score.ci[1], r.progress_ratio.mean,
                      r.progress_ratio.ci[0], r.progress_ratio.ci[1], r.route_completion.mean, r.at_fault_episodes,
                      r.at_fault_by_kind.at("vehicle"), r.at_fault_by_kind.at("vru"), r.at_fault_by_kind.at("static"),
                      r.at_fault_outside_box, r.failed.empty() ? "-" : fmt::format("{}", fmt::join(r.failed, ", ")));
  }
  md += "\nScore: nuPlan's closed-loop structure (no at-fault collision x drivable area x making progress x red "
        "light x driving direction, times the weighted mean of progress, time to collision, speed limit and comfort), the constants of "
        "configs/scoring. [a, b]: 95% bootstrap interval over scenarios. Outside the box: at-fault contacts only "
        "with what sticks out of an object's annotated box (loads, booms, cones, background).\n";
  return md;
}

namespace {

// An experiment loaded for either loop: its config, scoring, rows and their stacks, fingerprints
// and why a row cannot run.
struct ExperimentSetup {
  ClosedLoopExperimentConfig cfg;
  fs::path dir;
  ScoringConfig scoring;
  std::string scoring_text;
  ClosedLoopParams params;  // paths resolved
  std::vector<RowConfig> rows;
  std::vector<std::string> labels;
  std::vector<PlanningStack> stacks;
  std::map<std::string, std::string> fingerprints;
  std::vector<std::string> missing;
};

ExperimentSetup loadSetup(const fs::path& config_file, const ClosedLoopSelection& sel) {
  ExperimentSetup e;
  e.cfg = loadYamlFile<ClosedLoopExperimentConfig>(config_file);
  if (!sel.rows.empty()) {  // another run's rows: the experiment's pairs among them
    e.cfg.rows = sel.rows;
    e.cfg.paired = pairsAmong(e.cfg.paired, rowLabels(e.cfg.rows, config_file.string()));
  }
  if (!sel.scenes.empty()) e.cfg.logs.scenes = sel.scenes;
  try {
    replanEverySteps(e.cfg.params, e.cfg.horizon);
  } catch (const std::invalid_argument& ex) {
    throw ConfigError(config_file.string() + ": " + ex.what());
  }
  e.dir = config_file.parent_path();
  const fs::path scoring_file = referencedFile(config_file, "scoring", e.cfg.scoring);
  e.scoring = loadYamlFile<ScoringConfig>(scoring_file);
  e.scoring_text = readFileText(scoring_file);
  for (const auto& r : e.cfg.rows) {
    if (sel.row.empty() || rowLabel(r) == sel.row) e.rows.push_back(r);
  }
  if (e.rows.empty()) throw ConfigError(config_file.string() + ": no row labelled '" + sel.row + "'");
  e.labels = rowLabels(e.rows, config_file.string());
  checkPairs(e.cfg.paired, rowLabels(e.cfg.rows, config_file.string()), config_file.string());
  e.params = e.cfg.params;
  if (e.params.visibility.any()) e.params.visibility.sensor_rig = resolveConfigPath(e.params.visibility.sensor_rig, e.dir).string();
  return e;
}

// The rows' stacks (after the scenarios have loaded: their errors come first) and fingerprints;
// `extra` goes into every fingerprint (what else the episodes depend on).
void buildStacks(ExperimentSetup& e, const fs::path& config_file, const LoopProvides& loop, const std::string& extra) {
  for (std::size_t r = 0; r < e.rows.size(); ++r) {
    try {
      e.stacks.emplace_back(e.rows[r].pipeline, loop, e.cfg.horizon, config_file.string() + ": horizon");
    } catch (const ConfigError& ex) {  // the row's planner file: name the experiment and the row
      throw ConfigError(fmt::format("{}: row '{}': planner: {}", config_file.string(), e.labels[r], ex.what()));
    }
    const std::string fp = closedLoopRowFingerprint(e.rows[r], e.cfg, e.scoring_text);
    e.fingerprints[e.labels[r]] = extra.empty() ? fp : fmt::format("{:016x}", fnv1a64(fp + "\n" + extra));
  }
}

// summary.json, comparison.json and summary.md over the episodes of `keys`.
std::string pdmsNote() {
  return "In this table the score is the PDMS: NC x DAC x (5 TTC + 5 EP + 2 C) / 12 of one plan per key frame, made from "
         "the logged state and tracked over the horizon against the logged agents; EP against the PDM-like planner on the "
         "same window; intervals over scenes. Progress and collisions are the rollouts'.\n\n";
}

// NAVSIM v2's EPDMS of each row with its terms' means (rows without EPDMS lines left out).
std::string epdmsMarkdown(const std::vector<ClosedLoopSummaryRow>& summary, const PdmsConfig& config) {
  std::string md = "## NAVSIM v2's EPDMS over the same rollouts\n\n| row | EPDMS | NC | DAC | DDC | EP | TTC | LK | HC | EC |\n"
                   "|---|---|---|---|---|---|---|---|---|---|\n";
  bool any = false;
  for (const auto& r : summary) {
    if (!r.epdms) continue;
    any = true;
    md += fmt::format("| {} | {:.3f} [{:.3f}, {:.3f}] |", r.name, r.epdms->mean, r.epdms->ci[0], r.epdms->ci[1]);
    for (const char* t : {"nc", "dac", "ddc", "ep", "ttc", "lk", "hc", "ec"}) {
      const auto it = r.epdms_terms.find(t);
      md += it == r.epdms_terms.end() ? " - |" : fmt::format(" {:.3f} |", it->second);
    }
    md += "\n";
  }
  if (!any) return "";
  return md + fmt::format("\nEPDMS = NC x DAC x DDC x (5 EP + 5 TTC + 2 LK + 2 HC + 2 EC) / 16 (pdm_score.hpp; EC's weight "
                          "left out at a scene's first key frame); the terms are their means over the key frames. The human "
                          "filter is {}: where the logged driver's own rollout scores 0 on NC, DAC, DDC, TTC or LK, the "
                          "term is 1 for every row (the results lines keep `score_unfiltered` too, NAVSIM's released "
                          "aggregate). Traffic-light compliance is not scored: the map expansion has no light states.\n\n",
                          config.v2.human_filter ? "on" : "off");
}

// `pdms` names NAVSIM's score where the lines' score is it (summary.md then says so and leaves out the
// per-episode sections: a line per key frame).
std::vector<ClosedLoopSummaryRow> writeSummaries(const ExperimentSetup& e, const ClosedLoopSelection& sel,
                                                 const std::vector<EpisodeKey>& keys, const ResultsLog& results,
                                                 const fs::path& out, const std::string& pdms = "") {
  std::set<std::string> wanted;
  for (const auto& k : keys) wanted.insert(k.episode);
  std::vector<ClosedLoopSummaryRow> summary;
  for (std::size_t r = 0; r < e.rows.size(); ++r) {
    summary.push_back(summarizeRow(e.labels[r], results.lines(), wanted, e.missing[r], e.cfg));
  }
  writeJsonFile(out / "summary.json", summaryJson(summary), 1);
  const std::string comparison = writeComparison(e.cfg, e.dir, sel, e.labels, results.lines(), wanted, summary, out);
  if (!pdms.empty()) {
    writeFileAtomically(out / "summary.md", "# " + pdms + " (NAVSIM v1's PDM score over the planner's horizon)\n\n" +
                                                closedLoopSummaryMarkdown(summary) + "\n" + pdmsNote() +
                                                epdmsMarkdown(summary, e.cfg.logs.pdms) + comparison);
    return summary;
  }
  writeFileAtomically(out / "summary.md", "# Closed loop\n\n" + closedLoopSummaryMarkdown(summary) + "\n" + comparison +
                                              trafficMarkdown(keys, e.labels, results.lines(), e.scoring.actor_near_m) +
                                              episodesMarkdown(keys, e.labels, out));
  return summary;
}

void logEpisode(const std::string& name, const std::string& label, const EpisodeResult& ep) {
  log().info("closedloop: {} / {}: score {:.3f}, {} ({} steps)", name, label, ep.metrics.score, ep.end_reason, ep.steps.size());
}

}  // namespace

std::vector<ClosedLoopSummaryRow> runClosedLoop(const fs::path& config_file, const fs::path& out,
                                                const ClosedLoopSelection& sel) {
  if (!sel.dataroot.empty()) return runClosedLoopOnLogs(config_file, out, sel);
  ExperimentSetup e = loadSetup(config_file, sel);
  const std::vector<LoadedScenario> scenarios = loadScenarios(e.cfg, config_file, sel);
  fs::create_directories(out / "scenarios");
  saveYamlFile(toYaml(e.cfg), out / "config.resolved.yaml");
  writeRunInfo(out, "closedloop");
  for (const auto& s : scenarios) saveYamlFile(toYaml(s.config), out / "scenarios" / (s.config.name + ".resolved.yaml"));
  buildStacks(e, config_file, LoopProvides{}, "");
  e.missing = rowsMissing(e.stacks, e.params, e.dir);
  ResultsLog results(out / "results.jsonl", e.fingerprints, "episode");
  Progress progress("closedloop", static_cast<std::int64_t>(scenarios.size() * e.rows.size()));
  std::vector<EpisodeKey> keys;
  for (const auto& sc : scenarios) {
    // episodes/<name>/, or episodes/<name>@<seed>/ for a scenario run with several seeds
    const bool several = std::count_if(scenarios.begin(), scenarios.end(),
                                       [&](const LoadedScenario& o) { return o.config.name == sc.config.name; }) > 1;
    keys.push_back({sc.config.name, sc.episode, sc.config.seed, sc.config.name, several});
    keys.back().folder = keys.back().title();
    const fs::path episode_dir = out / "episodes" / keys.back().folder;
    std::vector<std::size_t> todo;
    for (std::size_t r = 0; r < e.rows.size(); ++r) {
      if (e.missing[r].empty() && !results.done(e.labels[r], sc.episode)) todo.push_back(r);
    }
    if (todo.empty()) {
      progress.advance(static_cast<std::int64_t>(e.rows.size()));
      continue;
    }
    const BuiltScenario built = buildScenario(sc.config, sc.file, out / "work" / keys.back().folder);
    const ExpertRun expert = cachedExpert(built, fmt::format("{}/{}", sc.episode, kEvaluationVersion),
                                          sel.expert_cache.empty() ? fs::path()
                                              : sel.expert_cache / fmt::format("{}@{}.expert.json", sc.config.name, sc.config.seed));
    const ClosedLoopParams episode_params = scenarioParams(e.params, sc);
    fs::create_directories(episode_dir);
    writeJsonFile(episode_dir / "roads.json", roadsJson(roadsOf(built.net, built.world)), -1);
    for (std::size_t r : todo) {
      EpisodeFilesObserver files(episode_dir / (fileSafeName(e.labels[r]) + ".jsonl"),
                                 keys.back().title() + " / " + e.labels[r]);
      const EpisodeResult ep = runEpisode(built, e.stacks[r], episode_params, e.scoring, expert, {&files});
      results.append(episodeLine(e.labels[r], keys.back(), ep));
      logEpisode(sc.config.name, e.labels[r], ep);
    }
    progress.advance(static_cast<std::int64_t>(e.rows.size()));
  }
  progress.finish();
  return writeSummaries(e, sel, keys, results, out);
}

namespace {

// The drivable area of a log's map near its path, as the pictures' road surface.
EpisodeRoads logRoads(const LoggedScene& scene, const EpisodeSetting& setting) {
  EpisodeRoads roads;
  const nuscenes::MapExpansion* map = scene.map();
  if (!map || !map->layers.count("drivable_area")) return roads;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
  for (const auto& p : setting.route_centreline) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  lo.array() -= 80.0;
  hi.array() += 80.0;
  for (const nuscenes::MapPolygon* poly : map->polygonsOf("drivable_area")) {
    const bool near = std::any_of(poly->exterior.begin(), poly->exterior.end(), [&](const Eigen::Vector2d& p) {
      return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
    });
    if (near) roads.junctions.push_back(poly->exterior);
  }
  return roads;
}

// The scenes of the run: the experiment's (or the split's) that the dataset holds, each checked.
std::vector<LoggedScene> loggedScenes(const nuscenes::Dataset& ds, const fs::path& dataroot, const LogLoopConfig& logs,
                                      const std::string& split) {
  std::vector<std::string> names = logs.scenes;
  if (names.empty()) names = splitScenes(dataroot, split);
  std::vector<LoggedScene> scenes;
  for (const auto& sc : ds.tables().scene) {
    if (names.empty() || std::find(names.begin(), names.end(), sc.name) != names.end()) scenes.emplace_back(ds, sc);
  }
  if (scenes.empty()) {
    throw ConfigError(fmt::format("closedloop --dataroot {}: no scene of split '{}' in the dataset", dataroot.string(), split));
  }
  return scenes;
}

}  // namespace

namespace {

// What the episodes of one log run share.
struct LogRun {
  const ExperimentSetup& e;
  ClosedLoopParams params;
  LogOccupancy* occupancy = nullptr;
  const SampleBuilder* key_frames = nullptr;  // PDMS: the log's key frames, for rows that need them
};

// PDMS's key-frame samples where a row needs what the log recorded (cameras, predictions by
// token): the open loop's observation of each key frame, its rows' camera channels loaded.
std::optional<SampleBuilder> keyFrameSamples(const nuscenes::Dataset& ds, const ExperimentSetup& e,
                                             const std::vector<LoggedScene>& scenes) {
  std::vector<const PlanningStack*> needing;
  for (std::size_t r = 0; r < e.stacks.size(); ++r) {
    if (e.missing[r].empty() && needsKeyFrameObservation(e.stacks[r])) needing.push_back(&e.stacks[r]);
  }
  if (needing.empty()) return std::nullopt;
  SampleBuilderParams params;
  params.future = 1;  // any key frame with a next one: the windows have the horizon's log ahead
  for (const auto& scene : scenes) params.scenes.push_back(scene.name());
  std::optional<SampleBuilder> samples(std::in_place, ds, params);
  samples->loadCameras(cameraChannels(needing));
  return samples;
}

EpisodeResult runLogEpisode(const LogRun& run, const LoggedScene& scene, const LogWindow& w, const EpisodeSetting& setting,
                            const PlanningStack& stack, const std::vector<StepObserver*>& observers) {
  TrafficContext context;
  context.tracks = &scene.tracks();
  context.log_start_s = w.start_s;
  context.ego_start = scene.egoStateAt(w.start_s);
  const auto traffic = makeTrafficBackend("log_replay", context);
  std::unique_ptr<ObservationProvider> observations;
  if (run.key_frames && needsKeyFrameObservation(stack)) {
    observations = std::make_unique<KeyFrameObservations>(*run.key_frames, scene, w, run.e.cfg.horizon);
  } else {
    observations = std::make_unique<LogObservations>(scene, w, run.params.box_range_m, run.e.cfg.horizon,
                                                     stack.readsOccupancy() ? run.occupancy : nullptr);
  }
  return runEpisode(setting, *traffic, *observations, stack, run.params, run.e.scoring, scene.expertProgress(w), observers);
}

// The PDMS of an episode into its results line: `score` becomes the PDMS (the closed-loop score
// kept as closed_loop_score), its terms beside it, and NAVSIM v2's EPDMS.
void addPdms(nlohmann::json& line, const PdmsScorer::Scored& scored) {
  line["closed_loop_score"] = line["score"];
  line["score"] = scored.v1.score;
  line["pdms"] = scored.pdms;
  line["epdms"] = scored.epdms;
}

}  // namespace

std::vector<ClosedLoopSummaryRow> runClosedLoopOnLogs(const fs::path& config_file, const fs::path& out,
                                                      const ClosedLoopSelection& sel) {
  ExperimentSetup e = loadSetup(config_file, sel);
  if (e.params.traffic != "scenario" && e.params.traffic != "log_replay") {
    throw ConfigError(config_file.string() + ": params.traffic '" + e.params.traffic + "': a loop on logs replays the log (log_replay)");
  }
  const bool pdms = e.cfg.logs.mode == "pdms";
  const std::string version = sel.version.empty() ? e.cfg.logs.version : sel.version;
  const std::string split = sel.split.empty() ? e.cfg.logs.split : sel.split;
  const auto ds = nuscenes::Dataset::load(sel.dataroot, version);
  const std::vector<LoggedScene> scenes = loggedScenes(ds, sel.dataroot, e.cfg.logs, split);
  fs::create_directories(out);
  saveYamlFile(toYaml(e.cfg), out / "config.resolved.yaml");
  writeRunInfo(out, "closedloop");
  std::optional<LogOccupancy> occupancy;
  const fs::path occupancy_index = e.cfg.logs.occupancy_index.empty() ? fs::path() : sel.dataroot / e.cfg.logs.occupancy_index;
  if (!occupancy_index.empty() && fs::exists(occupancy_index)) occupancy.emplace(occupancy_index);
  buildStacks(e, config_file, kLoopOnLogs, fmt::format("{}\n{}\n{}\n{}", fs::weakly_canonical(sel.dataroot).string(), version,
                                                   split, emitYaml(toYaml(e.cfg.logs))));
  for (const auto& stack : e.stacks) e.missing.push_back(logLoopProblem(stack, occupancy.has_value(), pdms));
  const std::optional<SampleBuilder> key_frames = pdms ? keyFrameSamples(ds, e, scenes) : std::nullopt;
  LogRun run{e, e.params, occupancy ? &*occupancy : nullptr, key_frames ? &*key_frames : nullptr};
  if (pdms) run.params.replan_rate_hz = 1.0 / e.cfg.horizon.seconds();  // one plan, tracked over the horizon
  // Whether a stack has what it reads in a window: the occupancy labels of every key frame it reads.
  const auto labelsCover = [&](const PlanningStack& stack, const LoggedScene& scene, const LogWindow& w) {
    return !stack.readsOccupancy() || (occupancy && occupancy->covers(scene, w));
  };
  PdmsScorer scorer(e.cfg.logs.pdms, e.scoring, e.cfg.horizon, config_file.string() + ": horizon", e.cfg.horizon.seconds(),
                    [&](const LoggedScene& scene, const LogWindow& w,
                        const PlanningStack& stack) -> std::optional<EpisodeResult> {
                      if (!labelsCover(stack, scene, w)) return std::nullopt;
                      return runLogEpisode(run, scene, w, scene.setting(w), stack, {});
                    });
  ResultsLog results(out / "results.jsonl", e.fingerprints, "episode");
  std::vector<std::pair<const LoggedScene*, LogWindow>> windows;
  for (const auto& scene : scenes) {
    for (const auto& w : pdms ? scene.keyFrameWindows(e.cfg.horizon.seconds()) : scene.windows(e.cfg.logs.window_s)) {
      windows.emplace_back(&scene, w);
    }
  }
  Progress progress("closedloop", static_cast<std::int64_t>(windows.size() * e.rows.size()));
  std::vector<EpisodeKey> keys;
  for (const auto& [scene, w] : windows) {
    // PDMS: grouped by scene for the intervals (windows of one scene are not independent).
    keys.push_back({pdms ? scene->name() : w.name, w.name, 0, fileFolderName(w.name)});
    const fs::path dir = out / "episodes" / keys.back().folder;
    const EpisodeSetting setting = scene->setting(w);  // the window's route, for every row
    if (!pdms) {
      fs::create_directories(dir);
      writeJsonFile(dir / "roads.json", roadsJson(logRoads(*scene, setting)), -1);
    }
    for (std::size_t r = 0; r < e.rows.size(); ++r) {
      if (!e.missing[r].empty() || results.done(e.labels[r], w.name)) continue;
      if (!labelsCover(e.stacks[r], *scene, w)) {  // a scene the labels leave out
        log().warn("closedloop: {} / {}: skipped, the occupancy index has no labels of some of its key frames", w.name,
                   e.labels[r]);
        continue;
      }
      EpisodeFilesObserver files(dir / (fileSafeName(e.labels[r]) + ".jsonl"), w.name + " / " + e.labels[r]);
      const std::vector<StepObserver*> observers = pdms ? std::vector<StepObserver*>{} : std::vector<StepObserver*>{&files};
      const EpisodeResult ep = runLogEpisode(run, *scene, w, setting, e.stacks[r], observers);
      nlohmann::json line = episodeLine(e.labels[r], keys.back(), ep);
      if (pdms) {
        addPdms(line, scorer.score(r, e.stacks[r], *scene, w, ep));
        line["sample"] = w.sample_token;  // the open loop's key for the same key frame
      }
      results.append(line);
      if (!pdms) logEpisode(w.name, e.labels[r], ep);
    }
    progress.advance(static_cast<std::int64_t>(e.rows.size()));
  }
  progress.finish();
  return writeSummaries(e, sel, keys, results, out, pdms ? "PDMS@" + fmt::format("{:g}", e.cfg.horizon.seconds()) + "s" : "");
}

}  // namespace occloop
