#include "sim/openloop/log_samples.hpp"

#include <algorithm>
#include <cmath>

#include "core/log/log.hpp"
#include "core/math/hash.hpp"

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

std::set<std::string> selectionScenes(const std::vector<std::string>& scene_names, double fraction) {
  if (!(fraction > 0.0 && fraction < 1.0)) throw std::invalid_argument("selection fraction must be in (0, 1)");
  std::vector<std::pair<std::uint64_t, std::string>> ranked;
  for (const auto& name : std::set<std::string>(scene_names.begin(), scene_names.end())) {
    ranked.emplace_back(fnv1a64("selection/" + name), name);
  }
  if (ranked.size() < 2) throw std::invalid_argument("a selection hold-out needs a split of at least two scenes");
  std::sort(ranked.begin(), ranked.end());
  const auto k = std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(fraction * ranked.size())), 1, ranked.size() - 1);
  std::set<std::string> out;
  for (std::size_t i = 0; i < k; ++i) out.insert(ranked[i].second);
  return out;
}

std::vector<std::string> splitSceneNames(const nuscenes::Dataset& ds, const std::filesystem::path& dataroot,
                                         const std::string& split) {
  std::vector<std::string> names = splitScenes(dataroot, split);
  if (names.empty()) {
    for (const auto& sc : ds.tables().scene) names.push_back(sc.name);
  }
  return names;
}

}  // namespace occloop
