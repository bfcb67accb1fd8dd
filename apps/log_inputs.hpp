#pragma once
// What the commands that learn from logs (train-gru, learn-weights) share: which dataset, which
// perception source and rasterizer make the planner's inputs, and the loop over a split's samples.

#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <string>

#include "core/formats/nuscenes/dataset.hpp"
#include "sim/openloop/sample_builder.hpp"

namespace occloop::apps {

// Where a command's logs come from: a dataroot, or the default synthetic set (generated or reused).
struct DatasetArgs {
  std::string dataroot;
  std::string synth_config = "configs/synth/default.yaml";
  std::string cache;
};
void addDatasetOptions(CLI::App* sub, DatasetArgs& args);
std::filesystem::path resolveDataroot(const DatasetArgs& args);

// The planner inputs of a log: keys of the command's config file (flat, beside its own keys).
struct LogInputs {
  std::string version = "v1.0-synth";
  SampleBuilderParams samples;
  std::string source = "gt_boxes", rasterizer = "boxes", classes = "vehicle_pedestrian";
  std::string planner = "configs/planners/stp3.yaml";
  template <class A>
  void visit(A& a) {
    a("version", version);
    a("samples", samples);
    a("source", source);
    a.oneOf("rasterizer", rasterizer, {"boxes", "occupancy", "segmentation"});
    a.oneOf("classes", classes, {"vehicle_pedestrian", "vehicle", "all", "full"});
    a("planner", planner);
  }
};

// How a split is cut to max_samples (> 0): its first samples, or samples spread evenly over it.
enum class SampleCut { First, Spread };

// Calls f(sample, input) for the samples of a split, with progress output.
void forEachSplitInput(const nuscenes::Dataset& ds, const std::filesystem::path& dataroot, const LogInputs& inputs,
                       const std::string& split, int max_samples, SampleCut cut,
                       const std::function<void(const OpenLoopSample&, const PlanningInput&)>& f);

}  // namespace occloop::apps
