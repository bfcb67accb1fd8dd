// The torch module's entry (apps/torch_module.hpp): its factories and its commands.

#include "apps/torch_module.hpp"

#include "perception/occnet/occnet_source.hpp"
#include "perception/sources/perception_source.hpp"
#include "planning/costs/cost_volume.hpp"
#include "planning/gru/registration.hpp"
#include "planning/refine/refiner.hpp"

namespace occloop::apps {
namespace {

std::vector<Command> addTorchCommands(CLI::App& app) {
  return {addTrainGruCommand(app), addTrainOccCommand(app), addCalibrateOccCommand(app), addInferCommand(app)};
}

}  // namespace
}  // namespace occloop::apps

extern "C" __attribute__((visibility("default"))) const occloop::apps::TorchModule* occloop_torch_module() {
  static const occloop::apps::TorchModule module{
      .make_occnet_source = &occloop::makeOccNetSource,
      .make_gru_refiner = &occloop::makeGruRefiner,
      .make_learned_cost_volume = &occloop::makeLearnedCostVolume,
      .add_commands = &occloop::apps::addTorchCommands,
  };
  return &module;
}
