// The .npy parser (in memory) and the .npz reader (through a file) on arbitrary bytes.
#include <span>

#include "core/formats/npy.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace occloop;
  fuzz::expectCleanRejection([&] {
    const NpyArray a = parseNpy(std::span(reinterpret_cast<const std::byte*>(data), size), "fuzz.npy");
    (void)a;
  });
  fuzz::expectCleanRejection([&] {
    const NpzArchive z = readNpz(fuzz::inputFile(data, size, "input.npz"));
    (void)z;
  });
  return 0;
}
