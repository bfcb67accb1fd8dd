#pragma once
// `occloop closedloop`: rows (the open loop's row config, one meaning in both loops) x scenarios,
// one episode each, into a results folder like the open loop's: config.resolved.yaml,
// run_info.yaml, the resolved scenarios, results.jsonl (a line per scenario x row, appended as each
// finishes; a rerun resumes), episodes/<scenario>/<row>.jsonl (the time series of every step),
// summary.json and summary.md (per row: the score and its sub-scores with 95% bootstrap intervals
// over scenarios, at-fault collisions by kind and inside / outside the annotated box).
//
//   rows:      [{name: "Bbox GT", source: gt_boxes, rasterizer: boxes, planner: ...}, ...]
//   scenarios: [../../scenarios/stopped_vehicle.yaml, ...]   # relative to this file
//   params:    {replan_rate_hz: 10, controller: lqr_pid}
//   horizon:   {steps: 6, dt: 0.5}   # ST-P3's, the default
//   scoring:   ../scoring/nuplan_closedloop.yaml

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "sim/closedloop/closed_loop_comparison.hpp"
#include "sim/closedloop/closed_loop_runner.hpp"
#include "sim/closedloop/pdm_score.hpp"
#include "sim/pipeline/bootstrap.hpp"
#include "sim/pipeline/pipeline_config.hpp"

namespace occloop {

// The closed loop on logs (`occloop closedloop --dataroot DIR`): which scenes, and how they are cut.
struct LogLoopConfig {
  std::string version = "v1.0-synth";
  std::string split = "synth_val";  // a split of <dataroot>/splits.yaml, or "all"
  std::vector<std::string> scenes;  // by name (empty: the split's)
  double window_s = 0.0;            // episodes of this length one after another (0: each scene whole)
  // The occupancy labels (an OpenOcc v1 index JSON or a folder of them, relative to the dataroot):
  // the occupancy at the simulated pose where the dataroot has them (LogOccupancy); empty: none.
  std::string occupancy_index = "occupancy/openocc_v1";
  // closed_loop: nuPlan's non-reactive closed loop over each window; pdms: NAVSIM's PDM score at
  // every key frame with a full horizon ahead (one plan from the logged state, tracked over the
  // horizon, pdm_score.hpp; window_s is not read), the results' score the PDMS.
  std::string mode = "closed_loop";
  PdmsConfig pdms;
  template <class A>
  void visit(A& a) {
    a.oneOf("mode", mode, {"closed_loop", "pdms"});
    a("pdms", pdms);
    a("version", version);
    a("split", split);
    a("scenes", scenes);
    a("window_s", window_s, Domain::closed(0, 100000));
    a("occupancy_index", occupancy_index);
  }
};

struct ClosedLoopExperimentConfig {
  std::vector<RowConfig> rows;
  std::vector<std::string> scenarios;
  ClosedLoopParams params;
  Horizon horizon;  // what every row plans (its planner file is checked against it)
  std::string scoring = "../scoring/nuplan_closedloop.yaml";
  int bootstrap = 1000;
  std::uint64_t seed = 0;
  // An open-loop summary.json (relative to this file) whose rows are ranked against the closed
  // loop's; empty: no open-vs-closed table. The CLI's --open-loop-summary overrides it.
  std::string open_loop_summary;
  LogLoopConfig logs;  // what --dataroot runs on
  // The paired differences of summary.md and comparison.json (regress's too): each row against its
  // versus row on the same scenarios; empty: every row against the first.
  std::vector<RowPair> paired;
  template <class A>
  void visit(A& a) {
    a.required("rows", rows);
    a("scenarios", scenarios);  // optional for `occloop regress`, which brings its own library
    a("params", params);
    a("horizon", horizon);
    a("scoring", scoring);
    a("bootstrap", bootstrap, Domain::closed(0, 1000000));
    a("seed", seed);
    a("open_loop_summary", open_loop_summary);
    a("logs", logs);
    a("paired", paired);
  }
};

// Narrows a run to one scenario file and / or one row label (empty: all).
struct ClosedLoopSelection {
  std::string scenario;
  std::string row;
  std::string open_loop_summary;  // overrides the experiment's (a path as given)
  // Another closed-loop run's summary.json whose rows' scores are ranked against this run's (e.g.
  // PDMS against the closed loop on the same logs); empty: none.
  std::string rank_against;
  // Runs the scenarios with this seed instead of their own (`seed`, or the first of `seeds`).
  std::optional<std::uint64_t> seed;
  // A folder for the scenarios' expert runs (<name>@<seed>.expert.json), shared by runs that
  // meet the same scenarios (the rows of a regression); empty: recorded each run.
  std::filesystem::path expert_cache;
  // A nuScenes-layout dataroot: the closed loop on its logs instead of the scenarios
  // (runClosedLoopOnLogs); version and split override the experiment's `logs`.
  std::filesystem::path dataroot;
  std::string version, split;
  // Replace the experiment's rows and (on logs) its scenes where not empty: `openloop --pdms`
  // scores the open loop's rows on its scenes with a PDMS experiment's constants.
  std::vector<RowConfig> rows;
  std::vector<std::string> scenes;
};

struct ClosedLoopSummaryRow {
  std::string name;
  int episodes = 0;
  IntervalEstimate score, progress_ratio, route_completion;
  int at_fault_episodes = 0;        // episodes with an at-fault collision
  int at_fault_outside_box = 0;     // of those collisions: contact only with what sticks out of a box
  std::map<std::string, int> at_fault_by_kind;
  std::vector<std::string> failed;  // scenarios with an at-fault collision
  std::string missing;              // why the row has no episodes
  // PDMS on logs: NAVSIM v2's EPDMS over the same rollouts, and the mean of each of its terms
  // (over the episodes that have it); unset elsewhere.
  std::optional<IntervalEstimate> epdms;
  std::map<std::string, double> epdms_terms;
};

// An episode's id in results.jsonl: <name>#<hash of the file's text> (an edited scenario is a new
// episode), with @<seed> where the run chose the seed (a list of seeds, or --seed).
std::string closedLoopEpisodeId(const std::filesystem::path& file, const ScenarioConfig& config, bool with_seed);

// What a row's episodes depend on (its pipeline, the loop's parameters, the scoring, the planner's
// files and checkpoints, the evaluation version): an edited row is rerun, never mixed in.
std::string closedLoopRowFingerprint(const RowConfig& row, const ClosedLoopExperimentConfig& cfg,
                                     const std::string& scoring_text);

// Loads the experiment and every scenario (errors before anything runs), runs what results.jsonl
// lacks, writes the summary and returns it. `config_file` anchors the relative paths.
std::vector<ClosedLoopSummaryRow> runClosedLoop(const std::filesystem::path& config_file, const std::filesystem::path& out,
                                                const ClosedLoopSelection& selection = {});

// nuPlan's non-reactive closed loop on the logs of selection.dataroot (log_episode.hpp): a
// results folder as runClosedLoop's, an episode per scene (or window of `logs.window_s`). Rows
// that cannot drive on logs are reported missing with the reason. Throws nuscenes::DatasetError
// for a scene with fewer than two key frames.
std::vector<ClosedLoopSummaryRow> runClosedLoopOnLogs(const std::filesystem::path& config_file,
                                                      const std::filesystem::path& out, const ClosedLoopSelection& selection);

std::string closedLoopSummaryMarkdown(const std::vector<ClosedLoopSummaryRow>& rows);

}  // namespace occloop
