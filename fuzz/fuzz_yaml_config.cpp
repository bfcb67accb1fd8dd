// The strict YAML loader on arbitrary text, filling the largest config structs: the synthetic
// world's and a closed-loop scenario's (their visit functions are in the headers).
#include "core/config/yaml_config.hpp"
#include "fuzz/fuzz_support.hpp"
#include "sim/closedloop/scenario.hpp"
#include "sim/synth/synth_logs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace occloop;
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expectCleanRejection([&] { (void)loadYamlString<SynthConfig>(text, "fuzz.yaml"); });
  fuzz::expectCleanRejection([&] { (void)loadYamlString<ScenarioConfig>(text, "fuzz.yaml"); });
  return 0;
}
