// The scenario loader (sim/closedloop/scenario_config.cpp: the YAML and every check that needs no
// road network) on arbitrary text, as `occloop check-scenario` and the regression runner read a
// scenario file before they build its net.
#include "fuzz/fuzz_support.hpp"
#include "sim/closedloop/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace occloop;
  const auto file = fuzz::inputFile(data, size, "scenario.yaml");
  fuzz::expectCleanRejection([&] {
    const ScenarioConfig c = loadScenario(file);
    for (const auto& tl : c.traffic_lights) {
      if (!tl.phases.empty()) (void)tl.stateAt(12.5, 4);
    }
  });
  return 0;
}
