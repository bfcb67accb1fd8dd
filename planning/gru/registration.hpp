#pragma once
// The learned planning parts' registrations, declared without torch's headers, so that the code
// that fills the registries (apps/registries.cpp, the planning benchmark) compiles without them.

namespace occloop {

// Adds "gru" to the refiner registry (spec.checkpoint names the trained model; gru_refiner.hpp).
void registerGruRefiner();

// Adds "learned" to the cost volume model registry (spec.checkpoint names the trained model;
// learned_cost_volume.hpp).
void registerLearnedCostVolume();

}  // namespace occloop
