// The nuScenes map-expansion reader on arbitrary JSON, then the geometry look-ups of every layer.
#include "core/formats/nuscenes/map_expansion.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace occloop;
  using namespace occloop::nuscenes;
  const auto file = fuzz::inputFile(data, size, "expansion.json");
  fuzz::expectCleanRejection([&] {
    const MapExpansion map = readMapExpansion(file);
    for (const auto& [layer, records] : map.layers) {
      (void)records;
      (void)map.polygonsOf(layer);
      (void)map.linesOf(layer);
    }
  });
  return 0;
}
