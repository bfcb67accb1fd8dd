#include "sim/closedloop/closed_loop_experiment.hpp"
#include "sim/closedloop/closed_loop_comparison.hpp"
#include "sim/closedloop/episode_bev.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <set>

#include "core/config/config_paths.hpp"
#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/json_io.hpp"
#include "core/log/log.hpp"
#include "core/math/hash.hpp"
#include "planning/planners/planner_config.hpp"
#include "sim/pipeline/results_log.hpp"
#include "sim/pipeline/run_info.hpp"
#include "sim/sensors/observation_cameras.hpp"

namespace occloop {
namespace fs = std::filesystem;

namespace {

// Bumped whenever the loop or a metric changes, so that a resumed run does not mix old lines in.
constexpr int kEvaluationVersion = 3;  // 2: traffic lights, driving direction, non_reactive mode; 3: overlap voxelizer, traffic warm-up and route traffic

struct LoadedScenario {
  fs::path file;
  ScenarioConfig config;
  std::string episode;  // <name>#<hash of the file>: an edited scenario is a new episode
};

// A scenario with a list of seeds, or run with another seed, is an episode per seed.
LoadedScenario loadedScenario(const fs::path& file, const std::optional<std::uint64_t>& seed) {
  LoadedScenario l{file, loadScenario(file), ""};
  if (seed || !l.config.seeds.empty()) l.config.seed = seed.value_or(l.config.seeds.front());
  l.episode = closedLoopEpisodeId(file, l.config, seed || !l.config.seeds.empty());
  return l;
}

std::vector<LoadedScenario> loadScenarios(const ClosedLoopExperimentConfig& cfg, const fs::path& config_file,
                                          const ClosedLoopSelection& sel) {
  std::vector<LoadedScenario> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < cfg.scenarios.size(); ++i) {
    const fs::path file = referencedFile(config_file, fmt::format("scenarios[{}]", i), cfg.scenarios[i]);
    if (!sel.scenario.empty() && fs::weakly_canonical(file) != fs::weakly_canonical(sel.scenario)) continue;
    LoadedScenario l = loadedScenario(file, sel.seed);
    if (!names.insert(l.config.name).second) throw ConfigError(file.string() + ": a second scenario named '" + l.config.name + "'");
    out.push_back(std::move(l));
  }
  if (!sel.scenario.empty() && out.empty()) {
    out.push_back(loadedScenario(sel.scenario, sel.seed));  // a scenario file outside the experiment's list runs on its own
  }
  if (out.empty()) throw ConfigError("closedloop: the experiment lists no scenarios (give `scenarios` or --scenario)");
  return out;
}

nlohmann::json collisionJson(const Collision& c) {
  return {{"t", c.t}, {"object", c.object}, {"kind", toString(c.kind)}, {"at_fault", c.at_fault},
          {"inside_box", c.inside_box}, {"ego_speed", c.ego_speed}};
}

nlohmann::json episodeLine(const std::string& row, const LoadedScenario& sc, const EpisodeResult& r) {
  const EpisodeMetrics& m = r.metrics;
  nlohmann::json j = {{"row", row}, {"scenario", sc.config.name}, {"episode", sc.episode}, {"seed", sc.config.seed},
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
  }
  return js;
}

// Paired differences against the first row and, where an open-loop summary is given, the rank
// agreement of the two loops: comparison.json, and the markdown for summary.md.
std::string writeComparison(const ClosedLoopExperimentConfig& cfg, const fs::path& dir, const ClosedLoopSelection& sel,
                            const std::vector<std::string>& labels, const std::vector<nlohmann::json>& lines,
                            const std::set<std::string>& wanted, const std::vector<ClosedLoopSummaryRow>& summary,
                            const fs::path& out) {
  const auto paired = labels.size() > 1 ? pairedDifferences(lines, labels, labels.front(), wanted, cfg.bootstrap, cfg.seed + 3)
                                        : std::vector<PairedDifference>{};
  std::vector<RankAgreement> ranks;
  const fs::path open = !sel.open_loop_summary.empty() ? fs::path(sel.open_loop_summary)
                        : cfg.open_loop_summary.empty() ? fs::path() : besideConfigOrGiven(dir, cfg.open_loop_summary);
  if (!open.empty()) {
    if (!fs::is_regular_file(open)) throw std::runtime_error("closedloop: no open-loop summary at " + open.string());
    std::vector<std::pair<std::string, double>> scores;
    for (const auto& r : summary) scores.emplace_back(r.name, r.episodes > 0 ? r.score.mean : NAN);
    ranks = openClosedAgreement(nlohmann::json::parse(readFileText(open)), scores);
  }
  nlohmann::ordered_json js = {{"paired", nlohmann::ordered_json::array()}, {"open_vs_closed", nlohmann::ordered_json::array()}};
  for (const auto& p : paired) {
    js["paired"].push_back({{"row", p.row}, {"versus", p.versus}, {"scenarios", p.scenarios},
                            {"score_difference", p.score.mean}, {"score_difference_ci", p.score.ci}});
  }
  for (const auto& r : ranks) {
    js["open_vs_closed"].push_back({{"open_metric", r.open_metric}, {"rows", r.rows}, {"spearman", r.spearman}, {"kendall_tau_b", r.kendall}});
  }
  if (!open.empty()) js["open_loop_summary"] = open.string();
  writeJsonFile(out / "comparison.json", js, 1);
  return comparisonMarkdown(paired, ranks);
}

// Per scenario and row, the share of steps with an actor near the ego: does the traffic come?
std::string trafficMarkdown(const std::vector<LoadedScenario>& scenarios, const std::vector<std::string>& labels,
                            const std::vector<nlohmann::json>& lines, double near_m) {
  std::string md = fmt::format("\n## Traffic near the ego\n\nShare of the steps with an actor within {:g} m of the ego.\n\n"
                               "| scenario |", near_m);
  for (const auto& label : labels) md += " " + label + " |";
  md += "\n|---|";
  for (std::size_t i = 0; i < labels.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& sc : scenarios) {
    md += "| " + sc.config.name + " |";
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
std::string episodesMarkdown(const std::vector<LoadedScenario>& scenarios, const std::vector<std::string>& labels,
                             const fs::path& out) {
  std::string md = "\n## Episodes\n";
  for (const auto& sc : scenarios) {
    md += "\n### " + sc.config.name + "\n\n";
    for (const auto& label : labels) {
      const std::string stem = "episodes/" + sc.config.name + "/" + fileSafeName(label);
      if (!fs::exists(out / (stem + ".bev.png"))) continue;
      md += fmt::format("{}: [plots]({}.png){}\n\n![{} / {}]({}.bev.png)\n\n", label, stem,
                        fs::exists(out / (stem + ".mp4")) ? fmt::format(", [video]({}.mp4)", stem) : "", sc.config.name,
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

std::vector<ClosedLoopSummaryRow> runClosedLoop(const fs::path& config_file, const fs::path& out,
                                                const ClosedLoopSelection& sel) {
  const auto cfg = loadYamlFile<ClosedLoopExperimentConfig>(config_file);
  const fs::path dir = config_file.parent_path();
  const fs::path scoring_file = referencedFile(config_file, "scoring", cfg.scoring);
  const auto scoring = loadYamlFile<ScoringConfig>(scoring_file);
  const std::vector<LoadedScenario> scenarios = loadScenarios(cfg, config_file, sel);
  std::vector<RowConfig> rows;
  for (const auto& r : cfg.rows) {
    if (sel.row.empty() || rowLabel(r) == sel.row) rows.push_back(r);
  }
  if (rows.empty()) throw ConfigError(config_file.string() + ": no row labelled '" + sel.row + "'");
  const std::vector<std::string> labels = rowLabels(rows, config_file.string());
  fs::create_directories(out / "scenarios");
  saveYamlFile(toYaml(cfg), out / "config.resolved.yaml");
  writeRunInfo(out, "closedloop");
  for (const auto& s : scenarios) saveYamlFile(toYaml(s.config), out / "scenarios" / (s.config.name + ".resolved.yaml"));

  ClosedLoopParams params = cfg.params;
  if (params.visibility.any()) params.visibility.sensor_rig = resolveConfigPath(params.visibility.sensor_rig, dir).string();

  std::vector<PlanningStack> stacks;
  std::map<std::string, std::string> fingerprints;
  const std::string scoring_text = readFileText(scoring_file);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    try {
      stacks.emplace_back(rows[r].pipeline);
    } catch (const ConfigError& e) {  // the row's planner file: name the experiment and the row
      throw ConfigError(fmt::format("{}: row '{}': planner: {}", config_file.string(), labels[r], e.what()));
    }
    fingerprints[labels[r]] = closedLoopRowFingerprint(rows[r], cfg, scoring_text);
  }
  const std::vector<std::string> missing = rowsMissing(stacks, params, dir);
  ResultsLog results(out / "results.jsonl", fingerprints, "episode");
  Progress progress("closedloop", static_cast<std::int64_t>(scenarios.size() * rows.size()));
  for (const auto& sc : scenarios) {
    std::vector<std::size_t> todo;
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (missing[r].empty() && !results.done(labels[r], sc.episode)) todo.push_back(r);
    }
    if (todo.empty()) {
      progress.advance(static_cast<std::int64_t>(rows.size()));
      continue;
    }
    const BuiltScenario built = buildScenario(sc.config, sc.file, out / "work" / sc.config.name);
    const ExpertRun expert = cachedExpert(built, fmt::format("{}/{}", sc.episode, kEvaluationVersion),
                                          sel.expert_cache.empty() ? fs::path()
                                              : sel.expert_cache / fmt::format("{}@{}.expert.json", sc.config.name, sc.config.seed));
    const ClosedLoopParams episode_params = scenarioParams(params, sc);
    fs::create_directories(out / "episodes" / sc.config.name);
    writeJsonFile(out / "episodes" / sc.config.name / "roads.json", roadsJson(roadsOf(built.net, built.world)), -1);
    for (std::size_t r : todo) {
      EpisodeFilesObserver files(out / "episodes" / sc.config.name / (fileSafeName(labels[r]) + ".jsonl"),
                                 sc.config.name + " / " + labels[r]);
      const EpisodeResult ep = runEpisode(built, stacks[r], episode_params, scoring, expert, {&files});
      results.append(episodeLine(labels[r], sc, ep));
      log().info("closedloop: {} / {}: score {:.3f}, {} ({} steps)", sc.config.name, labels[r], ep.metrics.score,
                 ep.end_reason, ep.steps.size());
    }
    progress.advance(static_cast<std::int64_t>(rows.size()));
  }
  progress.finish();

  std::set<std::string> wanted;
  for (const auto& s : scenarios) wanted.insert(s.episode);
  std::vector<ClosedLoopSummaryRow> summary;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    summary.push_back(summarizeRow(labels[r], results.lines(), wanted, missing[r], cfg));
  }
  writeJsonFile(out / "summary.json", summaryJson(summary), 1);
  const std::string comparison = writeComparison(cfg, dir, sel, labels, results.lines(), wanted, summary, out);
  writeFileAtomically(out / "summary.md", "# Closed loop\n\n" + closedLoopSummaryMarkdown(summary) + "\n" + comparison +
                                              trafficMarkdown(scenarios, labels, results.lines(), scoring.actor_near_m) +
                                              episodesMarkdown(scenarios, labels, out));
  return summary;
}

}  // namespace occloop
