#include "perception/occnet/occnet_source.hpp"

#include <stdexcept>

#include "perception/sources/perception_source.hpp"

namespace occloop {

void registerOccNetSource() {
  registerBuiltinPerceptionSources();
  perceptionSourceRegistry().add("occnet", [](const SourceOptions&) -> std::unique_ptr<PerceptionSource> {
    throw std::invalid_argument("perception source 'occnet': no trained OccNet model is available in this build");
  });
}

}  // namespace occloop
