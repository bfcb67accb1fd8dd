#include "sim/openloop/log_samples.hpp"

#include "core/log/log.hpp"

namespace occloop {

void forEachSplitInput(const nuscenes::Dataset& ds, const std::filesystem::path& dataroot, const LogInputs& inputs,
                       const PlanningStack& stack, const std::string& split, int max_samples, SampleCut cut,
                       const std::function<void(const OpenLoopSample&, const PlanningInput&)>& f) {
  if (!stack.available()) throw std::invalid_argument("the pipeline cannot run here: " + stack.missing());
  SampleBuilderParams sp = inputs.samples;
  sp.scenes = splitScenes(dataroot, split);
  const SampleBuilder builder(ds, sp);
  const std::vector<nuscenes::Token> tokens = cutTokens(builder.tokens(), max_samples, cut);
  Progress progress("samples " + split, static_cast<std::int64_t>(tokens.size()));
  for (const auto& token : tokens) {
    progress.advance();
    const OpenLoopSample s = builder.build(token);
    f(s, stack.input(s.observation, stack.estimate(s.observation), expertEndpoint(s)));
  }
  progress.finish();
}

}  // namespace occloop
