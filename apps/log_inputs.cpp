#include "apps/log_inputs.hpp"

#include "apps/commands.hpp"
#include "core/log/log.hpp"
#include "planning/raster/rasterizer.hpp"

namespace occloop::apps {

void addDatasetOptions(CLI::App* sub, DatasetArgs& args) {
  sub->add_option("--dataroot", args.dataroot, "Dataroot (default: the default synthetic set, generated or reused)");
  sub->add_option("--synth-config", args.synth_config, "Synthetic set config when no dataroot is given")->capture_default_str();
  sub->add_option("--cache", args.cache, "Where generated sets are kept (default: $OCCLOOP_CACHE or .cache)");
}

std::filesystem::path resolveDataroot(const DatasetArgs& args) {
  return !args.dataroot.empty() ? std::filesystem::path(args.dataroot) : ensureSynthSet(args.synth_config, args.cache);
}

void forEachSplitInput(const nuscenes::Dataset& ds, const std::filesystem::path& dataroot, const LogInputs& inputs,
                       const std::string& split, int max_samples, SampleCut cut,
                       const std::function<void(const OpenLoopSample&, const PlanningInput&)>& f) {
  SampleBuilderParams sp = inputs.samples;
  sp.scenes = splitScenes(dataroot, split);
  const SampleBuilder builder(ds, sp);
  std::vector<nuscenes::Token> tokens = builder.tokens();
  if (max_samples > 0 && static_cast<int>(tokens.size()) > max_samples) {
    if (cut == SampleCut::First) {
      tokens.resize(max_samples);
    } else {
      std::vector<nuscenes::Token> spread;
      for (int i = 0; i < max_samples; ++i) spread.push_back(tokens[i * tokens.size() / max_samples]);
      tokens = spread;
    }
  }
  const auto source = makePerceptionSource(inputs.source);
  RasterizerParams rp;
  rp.classes = inputs.classes;
  const auto raster = makeRasterizer(inputs.rasterizer, rp);
  Progress progress("samples " + split, static_cast<std::int64_t>(tokens.size()));
  for (const auto& token : tokens) {
    progress.advance();
    const OpenLoopSample s = builder.build(token);
    f(s, planningInputOf(s, source->estimate(s.observation), *raster));
  }
  progress.finish();
}

}  // namespace occloop::apps
