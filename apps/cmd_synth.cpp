// occloop synth --config configs/synth/default.yaml --out DIR: synthetic logs in the nuScenes format.

#include <tbb/global_control.h>

#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "apps/cli_checks.hpp"
#include "apps/commands.hpp"
#include "core/config/yaml_config.hpp"
#include "sim/synth/synth_logs.hpp"

namespace occloop::apps {
namespace {

struct SynthArgs {
  std::string config = "configs/synth/default.yaml";
  std::string out;
  int threads = 0;
};

int runSynth(const SynthArgs& args) {
  const auto config = loadYamlFile<SynthConfig>(args.config);
  if (const std::string problem = synthVersionProblem(config); !problem.empty()) {
    throw ConfigError(args.config + ": key 'version': " + problem);
  }
  if (const std::string problem = synthGridsProblem(config); !problem.empty()) {
    throw ConfigError(args.config + ": key 'occupancy_grids': " + problem);
  }
  std::unique_ptr<tbb::global_control> threads;
  if (args.threads > 0) {
    threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, args.threads);
  }
  const SynthSummary s = generateSynthLogs(config, args.out, std::filesystem::path(args.config).parent_path());
  std::cout << fmt::format("{}: {} scenes ({} written, {} reused), {} key frames, {} annotations, {} LiDAR points, "
                           "{:.1f} s\n",
                           args.out, config.scenes, s.scenes_written, s.scenes_reused, s.key_frames, s.annotations,
                           s.lidar_points, s.seconds);
  std::cout << "splits: " << s.train_scenes.size() << " synth_train, " << s.val_scenes.size()
            << " synth_val (splits.yaml)\n";
  if (s.key_frames > 0) {
    std::cout << fmt::format("key frames with an irregular actor within 30 m: {:.1f}%, with a static obstacle "
                             "(cone/barrier) within 30 m: {:.1f}%\n",
                             100.0 * s.irregular_frames / s.key_frames, 100.0 * s.obstacle_frames / s.key_frames);
  }
  return 0;
}

}  // namespace

Command addSynthCommand(CLI::App& app) {
  auto args = std::make_shared<SynthArgs>();
  CLI::App* sub = app.add_subcommand("synth", "Generate synthetic logs in the nuScenes format (resumes)");
  sub->add_option("--config", args->config, "Synthetic set config")->capture_default_str()->check(CLI::ExistingFile);
  sub->add_option("--out", args->out, "Output dataroot")->required();
  sub->add_option("--threads", args->threads, "Worker threads for ray casting (0: all cores)")
      ->check(inDomain(Domain::closed(0, 1024)));
  return {sub, [args] { return runSynth(*args); }};
}

}  // namespace occloop::apps
