// The OpenOcc v1 index reader on arbitrary JSON.
#include "core/formats/occupancy_io.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace occloop;
  const auto file = fuzz::inputFile(data, size, "index.json");
  fuzz::expectCleanRejection([&] { (void)readOpenOccIndex(file); });
  return 0;
}
