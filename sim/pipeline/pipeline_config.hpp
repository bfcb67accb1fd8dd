#pragma once
// What turns an observation into a plan, as data: the perception source (with its options and an
// optional noise model), the rasterizer and its class subset, the planner file, and the planner's
// target. One meaning in every command that plans: `openloop` rows, `sweep`, `train-gru`,
// `learn-weights` and the closed loop.
//
//   source: gt_boxes            # a perception source (registry)
//   source_options: {path: ...}  # pred_boxes / pred_occupancy: the predictions file
//   noise: {drop: 0.2}           # optional: the source's output perturbed ("noisy GT (...)")
//   target: none                 # none | gt_endpoint (the expert's end point; it leaks the answer)
//   rasterizer: boxes            # a rasterizer (registry)
//   classes: vehicle_pedestrian  # the rasterizer's class subset
//   planner: configs/planners/stp3.yaml
//
// Names are checked against the registries when the file is read: an unknown name is an error
// naming the file, line and key, with the registry's names.

#include <string>
#include <vector>

#include "perception/sources/noisy_source.hpp"
#include "perception/sources/perception_source.hpp"
#include "planning/raster/rasterizer.hpp"

namespace occloop {

struct PipelineConfig {
  std::string source = "gt_boxes";
  SourceOptions source_options;
  NoiseModel noise;
  std::string target = "none";
  std::string rasterizer = "boxes";
  std::string classes = "vehicle_pedestrian";
  std::string planner = "configs/planners/stp3.yaml";
  template <class A>
  void visit(A& a) {
    a.named("source", source, "perception source", perceptionSourceNames());
    a("source_options", source_options);
    a("noise", noise);
    a.oneOf("target", target, {"none", "gt_endpoint"});
    a.named("rasterizer", rasterizer, "rasterizer", rasterizerNames());
    a.oneOf("classes", classes, rasterizerClassSubsets());
    a("planner", planner);
  }
  bool targetsExpertEndpoint() const { return target == "gt_endpoint"; }
};

// An experiment's row: a named pipeline (its keys beside the name).
struct RowConfig {
  std::string name;  // e.g. "Bbox GT"
  PipelineConfig pipeline;
  template <class A>
  void visit(A& a) {
    a.required("name", name);
    pipeline.visit(a);
  }
};

// The label a row is reported under: its name, with " - noisy GT (<model>)" appended when a noise
// model is set and " - target: GT end point" when the target leaks the answer (unless the name
// says so already).
std::string rowLabel(const RowConfig& row);

// The rows' labels in order; throws ConfigError (naming `source`) when two rows share one.
std::vector<std::string> rowLabels(const std::vector<RowConfig>& rows, const std::string& source);

// The file a pipeline's source reads (source_options.path: predictions, a checkpoint), stamped by
// size and modification time for the results' fingerprints ("\n<size> <mtime>"; empty where the
// path is not a file): one rewritten in place gives other results.
std::string sourceFileStamp(const PipelineConfig& pipeline);

}  // namespace occloop
