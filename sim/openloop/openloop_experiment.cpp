#include "sim/openloop/openloop_experiment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "core/config/yaml_config.hpp"
#include "core/formats/file_io.hpp"
#include "core/formats/json_io.hpp"
#include "core/log/log.hpp"
#include "core/math/hash.hpp"
#include "planning/planners/planner_config.hpp"
#include "planning/viz/plan_render.hpp"
#include "sim/openloop/metric_ground_truth.hpp"
#include "sim/openloop/openloop_export.hpp"
#include "sim/pipeline/planning_stack.hpp"
#include "sim/pipeline/results_log.hpp"
#include "sim/pipeline/run_info.hpp"

namespace occloop {
namespace fs = std::filesystem;

namespace {

// Bumped whenever the evaluation itself changes (what an observation holds, how a metric is
// computed), so that a resumed run does not mix lines computed by an older evaluation.
constexpr int kEvaluationVersion = 6;  // 2: the map expansion in every observation; 3: box-invisible hits; 4: occupancy with the rotated box; 5: CAN-bus ego state; 6: stp3 = ST-P3's grid rule, stp3_exact, uniad, point

// The rows built: one planning stack each, in row order.
struct Rows {
  std::vector<std::string> labels;
  std::vector<PlanningStack> stacks;
  std::vector<std::string> missing;  // per row: why it has no numbers (empty: it has)
};

Rows buildRows(const OpenLoopConfig& cfg) {
  Rows rows;
  rows.labels = rowLabels(cfg.rows, "open-loop config");
  for (std::size_t r = 0; r < cfg.rows.size(); ++r) {
    const RowConfig& row = cfg.rows[r];
    try {
      rows.stacks.emplace_back(row.pipeline, LoopProvides{/*route_centreline=*/cfg.samples.route == "logged", /*expert_future=*/true}, logHorizon(cfg.samples),
                               "samples.future (the log's key frames, 0.5 s apart)");
    } catch (const ConfigError& e) {  // the row's planner file: name the row (the command names the experiment)
      throw ConfigError(fmt::format("row '{}': planner: {}", rows.labels[r], e.what()));
    }
    rows.missing.push_back(rows.stacks.back().missing());
  }
  return rows;
}

ResultsLog openResults(const OpenLoopConfig& cfg, const Rows& rows, const fs::path& dataroot, const fs::path& out) {
  const std::string dataset = datasetIdentity(dataroot, cfg.version);
  std::map<std::string, std::string> fingerprints;  // label -> fingerprint
  for (std::size_t r = 0; r < cfg.rows.size(); ++r) fingerprints[rows.labels[r]] = rowFingerprint(cfg, cfg.rows[r], dataset);
  return ResultsLog(out / "results.jsonl", fingerprints, "sample");
}

// Plans every row that has no line for the sample yet and appends its line.
void runSample(const OpenLoopConfig& cfg, const OpenLoopSample& s, Rows& rows, ResultsLog& results) {
  MetricGroundTruth gt = metricGroundTruth(s, cfg.metric_classes);
  const std::string& token = s.observation.sample_token;
  for (std::size_t r = 0; r < rows.stacks.size(); ++r) {
    const PlanningStack& stack = rows.stacks[r];
    if (!stack.available() || results.done(rows.labels[r], token)) continue;
    PlanningInput input;
    try {  // a predictions file without this sample, an estimate without the rasterizer's layers
      input = stack.input(s.observation, stack.estimate(s.observation), expertEndpoint(s));
    } catch (const std::invalid_argument& e) {
      rows.missing[r] = e.what();
      continue;
    }
    const Plan plan = stack.plan(input);
    if (plan.trajectory.size() != s.gt_future.size()) {
      throw ConfigError(fmt::format("row '{}' plans {} steps, but the samples hold {} future key frames "
                                    "(samples.future); the metrics compare them step by step: make them equal",
                                    rows.labels[r], plan.trajectory.size(), s.gt_future.size()));
    }
    nlohmann::json line = scorePlan(gt, plan.trajectory);
    line["row"] = rows.labels[r];
    line["sample"] = token;
    line["scene"] = s.observation.scene;
    line["command"] = std::string(toString(s.observation.route.command));
    if (!cfg.export_dir.empty()) exportSample(cfg.export_dir, rows.labels[r], s, gt.boxes);
    results.append(std::move(line));
  }
}

// One row's plan on a sample, drawn with the GT boxes (planned on the row's own input, as scored;
// a source with temporal state, occnet, sees the sample as a scene's first here).
std::optional<ImageRGB> snapshotPanel(const SampleBuilder& builder, const Rows& rows, const std::string& sample,
                                      std::size_t r, bool collides) {
  const PlanningStack& stack = rows.stacks[r];
  if (!stack.available()) return std::nullopt;
  const OpenLoopSample s = builder.build(nuscenes::Token::fromString(sample));
  PlanningStack::Step step = stack.run(s.observation, expertEndpoint(s));
  step.input.boxes = s.observation.gt_boxes;
  PlanRenderOptions options;
  options.half_range_m = 30.0;
  options.pixels_per_m = 10.0;
  options.max_candidates_drawn = 300;
  return renderPlan(step.input, step.plan,
                    fmt::format("{}: {} (occupancy-based collision: {})", rows.labels[r], sample.substr(0, 8),
                                collides ? "yes" : "no"),
                    options);
}

}  // namespace

std::string datasetIdentity(const fs::path& dataroot, const std::string& version) {
  std::string dataset = fs::weakly_canonical(dataroot).string();
  for (const char* table : {"scene.json", "sample.json", "sample_annotation.json", "ego_pose.json"}) {
    const fs::path f = dataroot / version / table;
    dataset += fmt::format(" {}:{}", table, fs::exists(f) ? static_cast<long long>(fs::file_size(f)) : -1LL);
  }
  return dataset;
}

std::string rowFingerprint(const OpenLoopConfig& cfg, const RowConfig& row, const std::string& dataset) {
  std::string text = emitYaml(toYaml(row)) + "\n" + emitYaml(toYaml(cfg.samples)) + "\n" + cfg.version + "\n" +
                     std::to_string(kEvaluationVersion) + "\n" + dataset + "\n" + cfg.metric_classes + "\n";
  text += plannerFingerprintText(row.pipeline.planner) + sourceFileStamp(row.pipeline);
  return fmt::format("{:016x}", fnv1a64(text));
}

namespace {

// paired_differences.json and its markdown: every row against the first row with samples (the
// experiment's reference, Bbox GT by default), or a table per reference of the configured pairs
// (the json's "pairs"; its "reference" and "rows" the first of them).
std::string writePairedDifferences(const OpenLoopConfig& cfg, const std::vector<OpenLoopSummaryRow>& summary,
                                   const std::vector<std::string>& labels, const std::vector<nlohmann::json>& lines,
                                   const std::set<std::string>& wanted, const SummaryOptions& options, const fs::path& out) {
  std::vector<std::pair<std::string, std::vector<std::string>>> groups;  // reference -> its rows, in order
  if (cfg.paired.empty()) {
    const auto reference = std::find_if(summary.begin(), summary.end(), [](const auto& r) { return r.samples > 0; });
    if (reference == summary.end()) return "";
    groups.push_back({reference->name, labels});
  }
  for (const RowPair& p : cfg.paired) {
    auto g = std::find_if(groups.begin(), groups.end(), [&](const auto& x) { return x.first == p.versus; });
    if (g == groups.end()) g = groups.insert(groups.end(), {p.versus, {}});
    g->second.push_back(p.row);
  }
  if (groups.empty()) return "";
  std::string md;
  nlohmann::ordered_json pairs = nlohmann::ordered_json::array();
  for (const auto& [reference, rows] : groups) {
    const auto diffs = pairedDifferences(reference, rows, lines, wanted, options);
    pairs.push_back(pairedDifferencesJson(reference, diffs));
    md += pairedDifferencesMarkdown(reference, diffs);
  }
  nlohmann::ordered_json js = pairs.front();
  if (!cfg.paired.empty()) js["pairs"] = pairs;
  writeJsonFile(out / "paired_differences.json", js, 1);
  return md;
}

// The captions of the config's sections by the label of their first row; a section naming no
// row is a ConfigError.
std::map<std::string, std::string> sectionCaptions(const OpenLoopConfig& cfg, const std::vector<std::string>& labels) {
  std::map<std::string, std::string> captions;
  for (const auto& s : cfg.sections) {
    if (std::find(labels.begin(), labels.end(), s.first_row) == labels.end()) {
      throw ConfigError(fmt::format("open-loop config: section '{}' starts at '{}', which is no row's label", s.caption, s.first_row));
    }
    captions[s.first_row] = s.caption;
  }
  return captions;
}

}  // namespace

std::vector<OpenLoopSummaryRow> runOpenLoop(const OpenLoopConfig& cfg, const fs::path& dataroot, const fs::path& out) {
  if (cfg.rows.empty()) throw ConfigError("open-loop config: no rows");
  fs::create_directories(out);
  saveYamlFile(toYaml(cfg), out / "config.resolved.yaml");
  writeRunInfo(out, "openloop");
  const auto ds = nuscenes::Dataset::load(dataroot, cfg.version);
  SampleBuilderParams sp = cfg.samples;
  if (sp.scenes.empty()) sp.scenes = splitScenes(dataroot, cfg.split);
  SampleBuilder builder(ds, sp);
  const std::vector<nuscenes::Token> tokens = cutTokens(builder.tokens(), cfg.max_samples, SampleCut::First);
  Rows rows = buildRows(cfg);
  std::vector<const PlanningStack*> stacks;
  for (const auto& stack : rows.stacks) stacks.push_back(&stack);
  builder.loadCameras(cameraChannels(stacks));
  const std::map<std::string, std::string> captions = sectionCaptions(cfg, rows.labels);  // before the long part
  checkPairs(cfg.paired, rows.labels, "open-loop config");
  ResultsLog results = openResults(cfg, rows, dataroot, out);

  Progress progress("openloop", static_cast<std::int64_t>(tokens.size()));
  for (const auto& token : tokens) {
    progress.advance();
    bool all_done = true;
    for (const auto& label : rows.labels) all_done = all_done && results.done(label, token.str());
    if (!all_done) runSample(cfg, builder.build(token), rows, results);
  }
  progress.finish();

  std::set<std::string> wanted;  // this run's samples (a resumed file may hold more)
  for (const auto& t : tokens) wanted.insert(t.str());
  std::vector<OpenLoopSummaryRow> summary;
  const SummaryOptions options{cfg.bootstrap, cfg.seed};
  for (std::size_t r = 0; r < rows.labels.size(); ++r) {
    summary.push_back(summarizeRow(rows.labels[r], results.lines(), wanted, rows.missing[r], options));
  }
  writeJsonFile(out / "summary.json", summaryJson(summary), 1);
  const std::string paired = writePairedDifferences(cfg, summary, rows.labels, results.lines(), wanted, options, out);
  writeFileAtomically(out / "summary.md", summaryMarkdown(summary, captions) + paired);
  writeOpenLoopReport(out / "report", cfg.report, summary, rows.labels, results.lines(), wanted,
                      [&](const std::string& sample, std::size_t r, bool collides) {
                        return snapshotPanel(builder, rows, sample, r, collides);
                      });
  return summary;
}

}  // namespace occloop
