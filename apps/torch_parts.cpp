// The forwarding registry entries and the loader of the torch module (apps/torch_module.hpp).

#include <mutex>

#include "apps/torch_module.hpp"
#include "core/process/plugin_module.hpp"
#include "perception/occnet/occnet_source.hpp"
#include "perception/sources/perception_source.hpp"
#include "planning/costs/cost_volume.hpp"
#include "planning/gru/registration.hpp"
#include "planning/refine/refiner.hpp"

namespace occloop::apps {

const TorchModule& torchModule() {
  // A failed load throws out of call_once, which leaves it to be tried again by the next call.
  static std::once_flag once;
  static const TorchModule* module = nullptr;
  std::call_once(once, [] {
    using Entry = const TorchModule* (*)();
    // The module lies beside the library this function is in (liboccloop_registries.so), which
    // the binary and the Python module both load. RTLD_GLOBAL: torch's own libraries and the
    // module's symbols for anything loaded after it.
    auto entry = reinterpret_cast<Entry>(loadModuleEntry(
        reinterpret_cast<const void*>(&registerTorchParts), kTorchModuleFile, kTorchModuleEntry,
        "the OccNet-family models, the GRU refiner and the learned cost volume", /*global=*/true));
    module = entry();
  });
  return *module;
}

void registerTorchParts() {
  registerBuiltinPerceptionSources();
  registerBuiltinRefiners();
  perceptionSourceRegistry().add(kOccNetSourceName, [](const SourceOptions& o) {
    return torchModule().make_occnet_source(o);
  });
  refinerRegistry().add(kGruRefinerName, [](const RefinerSpec& spec) { return torchModule().make_gru_refiner(spec); });
  costVolumeModelRegistry().add(kLearnedCostVolumeName, [](const CostVolumeSpec& spec) {
    return torchModule().make_learned_cost_volume(spec);
  });
}

}  // namespace occloop::apps
