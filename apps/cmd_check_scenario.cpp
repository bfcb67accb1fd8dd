// occloop check-scenario FILE... [--out DIR]: validates each scenario (its schema, then every name
// against the net: edges, lanes, positions, signals) and draws it to <out>/<name>.png without
// running it. Every file is checked; the exit code is 1 when any is malformed.

#include <fmt/format.h>

#include <unistd.h>

#include <iostream>
#include <memory>

#include "apps/commands.hpp"
#include "core/config/yaml_config.hpp"
#include "core/formats/image_io.hpp"
#include "sim/closedloop/scenario.hpp"
#include "sim/closedloop/scenario_render.hpp"

namespace occloop::apps {
namespace fs = std::filesystem;
namespace {

struct CheckScenarioArgs {
  std::vector<std::string> files;
  std::string out = "results/check_scenario";
};

// Checks and draws one scenario; returns the error text (empty when it is fine).
std::string checkOne(const fs::path& file, const fs::path& out, const fs::path& work) {
  try {
    const ScenarioConfig config = loadScenario(file);
    const BuiltScenario built = buildScenario(config, file, work / config.name);
    const fs::path png = out / (config.name + ".png");
    writePng(png, renderScenario(built));
    std::cout << fmt::format("ok: {}: {} actors ({} parked), {} construction zones, {} lane closures ({} stand-ins for SUMO), "
                             "{} crossing pedestrians, route {:.0f} m, {} seed(s) -> {}\n",
                             file.string(), built.config.actors.size(), built.parked.size(),
                             config.static_objects.construction_zones.size(), config.static_objects.lane_closures.size(),
                             built.stand_ins.size(), config.pedestrians.size(), built.route_length, config.seedList().size(),
                             png.string());
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

int runCheckScenario(const CheckScenarioArgs& args) {
  fs::create_directories(args.out);
  // The nets and worlds are built in a temporary folder of this run, removed at the end.
  const fs::path work = fs::temp_directory_path() / fmt::format("occloop-check-scenario-{}", ::getpid());
  std::vector<std::string> errors;
  for (const auto& f : args.files) {
    const std::string error = checkOne(f, args.out, work);
    if (!error.empty()) {
      std::cout << "error: " << error << "\n";
      errors.push_back(error);
    }
  }
  fs::remove_all(work);
  std::cout << fmt::format("check-scenario: {} of {} scenarios are fine\n", args.files.size() - errors.size(), args.files.size());
  return errors.empty() ? 0 : 1;
}

}  // namespace

Command addCheckScenarioCommand(CLI::App& app) {
  auto args = std::make_shared<CheckScenarioArgs>();
  CLI::App* sub = app.add_subcommand("check-scenario", "Validate scenario files against their nets and draw them, without running them");
  sub->add_option("files", args->files, "Scenario files")->required()->check(CLI::ExistingFile);
  sub->add_option("--out", args->out, "Folder for the pictures (<name>.png)")->capture_default_str();
  return {sub, [args] { return runCheckScenario(*args); }};
}

}  // namespace occloop::apps
