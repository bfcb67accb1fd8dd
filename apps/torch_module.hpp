#pragma once
// The torch module: every part of OccLoop that runs torch (the OccNet-family perception source,
// the GRU refiner, the learned cost volume, and the commands train-gru, train-occ and infer) in a
// shared library of its own, liboccloop_torch.so, beside liboccloop_registries.so. Loading
// libtorch costs a process about half a second, so the binary and the Python module load it only
// when a run needs one of these parts: the registries hold forwarding entries under their names
// (registerTorchParts) that load the module on first use, and main() loads it for a command the
// binary does not have itself.
//
// This header is the module's whole interface, declared without torch's headers.

#include <CLI/CLI.hpp>

#include <memory>
#include <vector>

#include "apps/commands.hpp"

namespace occloop {
class PerceptionSource;
struct SourceOptions;
class Refiner;
struct RefinerSpec;
class CostVolumeModel;
struct CostVolumeSpec;
}  // namespace occloop

namespace occloop::apps {

// What the module offers: the factories behind the registry names and its commands.
struct TorchModule {
  std::unique_ptr<PerceptionSource> (*make_occnet_source)(const SourceOptions&);
  std::unique_ptr<Refiner> (*make_gru_refiner)(const RefinerSpec&);
  std::unique_ptr<CostVolumeModel> (*make_learned_cost_volume)(const CostVolumeSpec&);
  std::vector<Command> (*add_commands)(CLI::App&);
};

// The module's one exported symbol (extern "C", so that dlsym finds it by this name).
inline constexpr const char* kTorchModuleEntry = "occloop_torch_module";
inline constexpr const char* kTorchModuleFile = "liboccloop_torch.so";

// The loaded module (loaded on the first call, thread-safe); throws std::runtime_error naming the
// file and the loader's reason where it cannot be loaded.
const TorchModule& torchModule();

// Adds the forwarding entries "occnet" (perception source), "gru" (refiner) and "learned" (cost
// volume model) to their registries.
void registerTorchParts();

}  // namespace occloop::apps
