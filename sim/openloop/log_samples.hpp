#pragma once
// What the commands that learn from logs (train-gru, learn-weights) share: which dataset and which
// pipeline make the planner's inputs (the keys of the command's config file, flat beside its own),
// and the loop over a split's samples.

#include <filesystem>
#include <functional>
#include <string>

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

}  // namespace occloop
