#pragma once
// The learned planning parts' registrations and factories, declared without torch's headers, so
// that the code that fills the registries (apps/, the planning benchmark) compiles without them.

#include <memory>

namespace occloop {

class Refiner;
struct RefinerSpec;
class CostVolumeModel;
struct CostVolumeSpec;

inline constexpr const char* kGruRefinerName = "gru";
inline constexpr const char* kLearnedCostVolumeName = "learned";

// The GRU refiner of spec.checkpoint (a model trained by occloop train-gru; gru_refiner.hpp);
// throws std::invalid_argument without one.
std::unique_ptr<Refiner> makeGruRefiner(const RefinerSpec& spec);
// Adds it to the refiner registry as "gru".
void registerGruRefiner();

// The learned cost volume of spec.checkpoint (learned_cost_volume.hpp); throws
// std::invalid_argument without one.
std::unique_ptr<CostVolumeModel> makeLearnedCostVolume(const CostVolumeSpec& spec);
// Adds it to the cost volume model registry as "learned".
void registerLearnedCostVolume();

}  // namespace occloop
