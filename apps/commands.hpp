#pragma once
// One function per subcommand: it adds its options to the app and returns the code to run once
// the command line is parsed.

#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <string>

namespace occloop::apps {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command addInfoCommand(CLI::App& app);
Command addRenderCommand(CLI::App& app);
Command addConvertOccCommand(CLI::App& app);
Command addRenderOccCommand(CLI::App& app);
Command addEvalOccCommand(CLI::App& app);
Command addEvalDetCommand(CLI::App& app);
Command addBaselineOccCommand(CLI::App& app);
Command addAnnotateOccCommand(CLI::App& app);
Command addPlanVizCommand(CLI::App& app);
Command addSynthCommand(CLI::App& app);
Command addOpenLoopCommand(CLI::App& app);
Command addCompareCommand(CLI::App& app);
Command addSweepCommand(CLI::App& app);
Command addTrainGruCommand(CLI::App& app);
Command addTrainOccCommand(CLI::App& app);
Command addInferCommand(CLI::App& app);
Command addCalibrateOccCommand(CLI::App& app);
Command addLearnWeightsCommand(CLI::App& app);
Command addClosedLoopCommand(CLI::App& app);
Command addRenderEpisodeCommand(CLI::App& app);
Command addRegressCommand(CLI::App& app);
Command addCheckScenarioCommand(CLI::App& app);
Command addMergeCommand(CLI::App& app);
Command addReportCommand(CLI::App& app);

}  // namespace occloop::apps
