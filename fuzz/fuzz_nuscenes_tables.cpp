// The nuScenes table readers on arbitrary JSON: sample_data and sample_annotation (the two big
// tables, streamed) and the map expansion.
#include "core/formats/nuscenes/map_expansion.hpp"
#include "core/formats/nuscenes/table_io.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace occloop;
  const auto file = fuzz::inputFile(data, size, "table.json");
  fuzz::expectCleanRejection([&] { (void)nuscenes::readSampleDataTable(file); });
  fuzz::expectCleanRejection([&] { (void)nuscenes::readSampleAnnotationTable(file); });
  fuzz::expectCleanRejection([&] { (void)nuscenes::readMapExpansion(file); });
  return 0;
}
