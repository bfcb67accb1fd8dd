#pragma once
// Every registry filled once (planners with the `python` one, rasterizers, cost terms,
// normalizations, refiners with the GRU, the learned cost volume, perception sources with
// OccNet's; the torch parts as entries that load the torch module on first use,
// apps/torch_module.hpp): the `occloop` binary and the Python module call it before they read a
// config.

namespace occloop::apps {

void registerAll();

}  // namespace occloop::apps
