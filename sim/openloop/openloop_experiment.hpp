#pragma once
// Open-loop comparison (`occloop openloop`): rows of (perception source, rasterizer, planner) over
// the samples of a split; per sample and row the field's L2 and collision metrics, written to
// results.jsonl as they finish (a rerun skips what is done); a summary table with 95% bootstrap
// confidence intervals over scenes.

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "perception/sources/noisy_source.hpp"
#include "sim/openloop/sample_builder.hpp"

namespace occloop {

struct OpenLoopRowConfig {
  std::string name;                 // e.g. "Bbox GT"
  std::string source = "gt_boxes";  // a perception source
  SourceOptions source_options;      // e.g. the predictions file of pred_boxes / pred_occupancy
  std::string rasterizer = "boxes";
  std::string classes = "vehicle_pedestrian";
  std::string planner = "configs/planners/stp3.yaml";
  NoiseModel noise;  // when set: the source's output perturbed; the row is labelled "noisy GT (...)"
  // The planner's target: none (ST-P3's nuScenes setup) or the GT end point, which leaks the answer
  // and so is named in the row's label.
  std::string target = "none";
  template <class A>
  void visit(A& a) {
    a.required("name", name);
    a("source", source);
    a("source_options", source_options);
    a("noise", noise);
    a.oneOf("target", target, {"none", "gt_endpoint"});
    a.oneOf("rasterizer", rasterizer, {"boxes", "occupancy", "segmentation"});
    a.oneOf("classes", classes, {"vehicle_pedestrian", "vehicle", "all", "full"});
    a("planner", planner);
  }
};

// The report folder (<out>/report): bar charts per horizon, an L2 chart, and BEV snapshots of
// samples where the two compared rows disagree on the occupancy-based collision.
struct OpenLoopReportConfig {
  std::vector<std::string> compare;  // two row labels; empty: the first two rows
  int snapshots = 4;
  template <class A>
  void visit(A& a) {
    a("compare", compare);
    a("snapshots", snapshots);
  }
};

struct OpenLoopConfig {
  std::string version = "v1.0-synth";
  std::string split = "synth_val";  // a list of <dataroot>/splits.yaml, or "all"
  SampleBuilderParams samples;
  std::vector<OpenLoopRowConfig> rows;
  int max_samples = 0;  // 0: all
  std::string export_dir;  // when set: per sample and row, what the metrics consumed, as .npz
  int bootstrap = 1000;
  std::uint64_t seed = 0;
  OpenLoopReportConfig report;
  // The box metric's GT obstacles: vehicle + pedestrian boxes (ST-P3) or vehicles only.
  std::string metric_classes = "vehicle_pedestrian";
  template <class A>
  void visit(A& a) {
    a.oneOf("metric_classes", metric_classes, {"vehicle_pedestrian", "vehicle"});
    a("report", report);
    a("version", version);
    a("split", split);
    a("samples", samples);
    a("rows", rows);
    a("max_samples", max_samples);
    a("export_dir", export_dir);
    a("bootstrap", bootstrap);
    a("seed", seed);
  }
};

struct OpenLoopSummaryRow {
  std::string name;
  int samples = 0;
  // [horizon 1, 2, 3 s]: mean and 95% CI.
  std::array<double, 3> l2{}, col{}, col_occ{};
  std::array<std::array<double, 2>, 3> l2_ci{}, col_ci{}, col_occ_ci{};
  // The other conventions: uniad (the value at step 2T) and any (any collision up to T, rotated box).
  std::array<double, 3> l2_uniad{}, col_uniad{}, col_any{};
  std::array<std::array<double, 2>, 3> l2_uniad_ci{}, col_uniad_ci{}, col_any_ci{};
  // Collisions with obstacles that vehicle + pedestrian boxes leave out (occupancy minus boxes), and
  // the fraction of samples whose expert path passes within 2 m of such an obstacle.
  std::array<double, 3> col_invisible{};
  std::array<std::array<double, 2>, 3> col_invisible_ci{};
  double exposed = std::nan("");
  std::array<double, 3> col_occ_any{};  // any collision up to T of the rotated box with the occupancy
  std::array<std::array<double, 2>, 3> col_occ_any_ci{};
  bool has_occ_metric = false;
  std::string missing;  // why the row has no numbers
};

// The label a row is reported under: its name, with " - noisy GT (<model>)" appended when a noise
// model is set and the name does not say so already.
std::string rowLabel(const OpenLoopRowConfig& row);

std::vector<OpenLoopSummaryRow> runOpenLoop(const OpenLoopConfig& config, const std::filesystem::path& dataroot,
                                            const std::filesystem::path& out_dir);
std::string summaryMarkdown(const std::vector<OpenLoopSummaryRow>& rows);

}  // namespace occloop
