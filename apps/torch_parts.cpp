// The forwarding registry entries and the loader of the torch module (apps/torch_module.hpp).

#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>

#include "apps/torch_module.hpp"
#include "perception/occnet/occnet_source.hpp"
#include "perception/sources/perception_source.hpp"
#include "planning/costs/cost_volume.hpp"
#include "planning/gru/registration.hpp"
#include "planning/refine/refiner.hpp"

namespace occloop::apps {
namespace {

// The module's file: beside the library this function is in (liboccloop_registries.so), which
// the binary and the Python module both load.
std::filesystem::path torchModulePath() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&registerTorchParts), &info) == 0 || info.dli_fname == nullptr) {
    throw std::runtime_error("cannot find the folder of liboccloop_registries.so to load the torch module from");
  }
  return std::filesystem::path(info.dli_fname).parent_path() / kTorchModuleFile;
}

const TorchModule& loadTorchModule() {
  const std::filesystem::path path = torchModulePath();
  // RTLD_GLOBAL: torch's own libraries and the module's symbols for anything loaded after it.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (handle == nullptr) {
    throw std::runtime_error("cannot load the torch module " + path.string() + " (the OccNet-family models, the GRU "
                             "refiner and the learned cost volume live there): " + dlerror());
  }
  using Entry = const TorchModule* (*)();
  auto entry = reinterpret_cast<Entry>(dlsym(handle, kTorchModuleEntry));
  if (entry == nullptr) {
    throw std::runtime_error("the torch module " + path.string() + " has no " + kTorchModuleEntry +
                             " (a file of another build?)");
  }
  return *entry();
}

}  // namespace

const TorchModule& torchModule() {
  // A failed load throws out of call_once, which leaves it to be tried again by the next call.
  static std::once_flag once;
  static const TorchModule* module = nullptr;
  std::call_once(once, [] { module = &loadTorchModule(); });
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
