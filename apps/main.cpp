// occloop: the command-line front end. Each subcommand lives in its own cmd_*.cpp.

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <new>
#include <string_view>
#include <vector>

#include "apps/cli_checks.hpp"
#include "apps/commands.hpp"
#include "apps/registries.hpp"
#include "apps/torch_module.hpp"
#include "core/log/log.hpp"
#include "core/process/allocator.hpp"

namespace {

// The subcommand the command line names: its first word that is neither an option nor the value
// of --log-level ("" for none).
std::string_view subcommandWord(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view word = argv[i];
    if (word == "--log-level") {
      ++i;
    } else if (!word.starts_with('-')) {
      return word;
    }
  }
  return "";
}

// The commands in this binary; those that run torch (train-gru, train-occ, calibrate-occ, infer) come from the
// torch module, loaded only where the command line names none of these (one of its commands, a
// typo, or none: the help lists them all).
std::vector<occloop::apps::Command> addCommands(CLI::App& app, std::string_view word) {
  std::vector<occloop::apps::Command> commands = {
      occloop::apps::addInfoCommand(app),
      occloop::apps::addRenderCommand(app),
      occloop::apps::addConvertOccCommand(app),
      occloop::apps::addRenderOccCommand(app),
      occloop::apps::addEvalOccCommand(app),
      occloop::apps::addEvalDetCommand(app),
      occloop::apps::addBaselineOccCommand(app),
      occloop::apps::addAnnotateOccCommand(app),
      occloop::apps::addPlanVizCommand(app),
      occloop::apps::addSynthCommand(app),
      occloop::apps::addOpenLoopCommand(app),
      occloop::apps::addCompareCommand(app),
      occloop::apps::addSweepCommand(app),
      occloop::apps::addLearnWeightsCommand(app),
      occloop::apps::addClosedLoopCommand(app),
      occloop::apps::addRenderEpisodeCommand(app),
      occloop::apps::addRegressCommand(app),
      occloop::apps::addCheckScenarioCommand(app),
      occloop::apps::addMergeCommand(app),
      occloop::apps::addReportCommand(app),
  };
  const CLI::App& added = app;
  const auto named = [&](const CLI::App* sub) { return sub->check_name(std::string(word)); };
  if (added.get_subcommands(named).empty()) {
    for (occloop::apps::Command& c : occloop::apps::torchModule().add_commands(app)) commands.push_back(std::move(c));
  }
  return commands;
}

}  // namespace

int main(int argc, char** argv) {
  occloop::keepFreedMemoryForReuse();  // before anything allocates much
  CLI::App app{"OccLoop: closed-loop motion planning with 3-D occupancy"};
  app.require_subcommand(1);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error or off")->capture_default_str();
  std::vector<occloop::apps::Command> commands;
  try {
    commands = addCommands(app, subcommandWord(argc, argv));
  } catch (const std::exception& e) {  // the torch module could not be loaded
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  occloop::apps::refuseEmptyText(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    occloop::setLogLevel(log_level);
    occloop::apps::registerAll();
    for (const auto& c : commands) {
      if (c.app->parsed()) return c.run();
    }
  } catch (const std::bad_alloc&) {
    // The sizes the configs multiply (samplers, sweeps) are checked before anything is allocated;
    // this is what is left: say what happened instead of a library's name for it.
    std::cerr << "error: out of memory: the run asked for more memory than this machine has (a size in the config or "
                 "the options too large?)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
