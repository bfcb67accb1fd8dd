#pragma once
// Open-loop comparison (`occloop openloop`): rows of (perception source, rasterizer, planner) over
// the samples of a split; per sample and row the field's L2 and collision metrics, written to
// results.jsonl as they finish (a rerun skips what is done); a summary table with 95% bootstrap
// confidence intervals over scenes, and the report folder.

#include <filesystem>
#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "sim/pipeline/row_pairs.hpp"
#include "sim/openloop/openloop_report.hpp"
#include "sim/openloop/openloop_summary.hpp"
#include "sim/openloop/sample_builder.hpp"
#include "sim/pipeline/pipeline_config.hpp"

namespace occloop {

// A caption for the rows of the summary's main table from `first_row` (a row label) on.
struct TableSection {
  std::string first_row;
  std::string caption;
  template <class A>
  void visit(A& a) {
    a.required("first_row", first_row);
    a.required("caption", caption);
  }
};

struct OpenLoopConfig {
  std::string version = "v1.0-synth";
  std::string split = "synth_val";  // a list of <dataroot>/splits.yaml, or "all"
  SampleBuilderParams samples;
  std::vector<RowConfig> rows;
  int max_samples = 0;  // 0: all
  std::string export_dir;  // when set: per sample and row, what the metrics consumed, as .npz
  int bootstrap = 1000;
  std::uint64_t seed = 0;
  OpenLoopReportConfig report;
  // The box metric's GT obstacles: vehicle + pedestrian boxes (ST-P3) or vehicles only.
  std::string metric_classes = "vehicle_pedestrian";
  std::vector<TableSection> sections;  // the main table split into captioned parts (none: one table)
  // The paired differences' pairs (a table per reference); empty: every row against the first row
  // with samples.
  std::vector<RowPair> paired;
  template <class A>
  void visit(A& a) {
    a.oneOf("metric_classes", metric_classes, {"vehicle_pedestrian", "vehicle"});
    a("report", report);
    a("version", version);
    a("split", split);
    a("samples", samples);
    a("rows", rows);
    a("max_samples", max_samples, Domain::closed(0, 100000000));
    a("export_dir", export_dir);
    a("bootstrap", bootstrap, Domain::closed(0, 1000000));
    a("seed", seed);
    a("sections", sections);
    a("paired", paired);
  }
};

// Runs every row on every sample (resuming <out>/results.jsonl), writes config.resolved.yaml,
// run_info.yaml, summary.json, summary.md and report/, and returns the summary rows in order.
std::vector<OpenLoopSummaryRow> runOpenLoop(const OpenLoopConfig& config, const std::filesystem::path& dataroot,
                                            const std::filesystem::path& out_dir);

// Where a dataset is and the sizes of its main tables: a set regenerated elsewhere or in place
// with other content has other results.
std::string datasetIdentity(const std::filesystem::path& dataroot, const std::string& version);

// What a row's results depend on: the row, the planner file (resolved, and its refiner checkpoint's
// size and time), the sample parameters, the metric's classes, the dataset and the evaluation
// version (and a predictions file's size and time). Lines of results.jsonl with another
// fingerprint are recomputed.
std::string rowFingerprint(const OpenLoopConfig& config, const RowConfig& row, const std::string& dataset);

}  // namespace occloop
