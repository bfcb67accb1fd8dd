#pragma once
// What the commands that learn from logs (train-gru, learn-weights) share: which dataset and which
// pipeline make the planner's inputs (the keys of the command's config file, flat beside its own),
// and the loop over a split's samples.

#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "core/formats/nuscenes/dataset.hpp"
#include "sim/openloop/sample_builder.hpp"
#include "sim/pipeline/pipeline_config.hpp"
#include "sim/pipeline/planning_stack.hpp"

namespace occloop {

struct LogInputs {
  std::string version = "v1.0-synth";
  SampleBuilderParams samples;
  PipelineConfig pipeline;  // its keys (source, rasterizer, planner, ...) beside version and samples
  template <class A>
  void visit(A& a) {
    a("version", version);
    a("samples", samples);
    pipeline.visit(a);
  }
};

// Calls f(sample, input) for the samples of a split with the stack's planning input (a
// gt_endpoint pipeline gets the expert's end point), with progress output. Throws
// std::invalid_argument when the stack is not available (e.g. a predictions file that is absent).
void forEachSplitInput(const nuscenes::Dataset& ds, const std::filesystem::path& dataroot, const LogInputs& inputs,
                       const PlanningStack& stack, const std::string& split, int max_samples, SampleCut cut,
                       const std::function<void(const OpenLoopSample&, const PlanningInput&)>& f);

// The scenes of a training split held out for model selection (choosing an epoch), so that no
// selection looks at the split whose numbers are reported: the round(fraction x n) scenes (at
// least one) whose names hash lowest (FNV-1a of "selection/<name>"). By name alone, so it works on
// any dataroot, real nuScenes included, and leaves the synthetic set (and its cache key) as it is.
// Throws std::invalid_argument unless 0 < fraction < 1 and the split has at least two scenes.
std::set<std::string> selectionScenes(const std::vector<std::string>& scene_names, double fraction);

// The scene names of a split (splitScenes; "all": every scene of the dataset).
std::vector<std::string> splitSceneNames(const nuscenes::Dataset& ds, const std::filesystem::path& dataroot,
                                         const std::string& split);

}  // namespace occloop
