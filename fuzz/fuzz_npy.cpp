// The .npy parser (in memory) and the .npz reader (through a file) on arbitrary bytes, and the
// occupancy readers on top of them (Occ3D and OpenOcc v2 npz, OpenOcc v1 _occ.npy: shapes, dtypes,
// label values).
#include <span>

#include "core/formats/npy.hpp"
#include "core/formats/occupancy_io.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace occloop;
  fuzz::expectCleanRejection([&] {
    const NpyArray a = parseNpy(std::span(reinterpret_cast<const std::byte*>(data), size), "fuzz.npy");
    (void)a;
  });
  const auto npz = fuzz::inputFile(data, size, "input.npz");
  fuzz::expectCleanRejection([&] { (void)readNpz(npz); });
  fuzz::expectCleanRejection([&] { (void)readOcc3d(npz); });
  fuzz::expectCleanRejection([&] { (void)readOpenOccV2(npz); });
  const auto v1 = fuzz::inputFile(data, size, "x_occ.npy");
  fuzz::expectCleanRejection(
      [&] { (void)readOpenOccV1(v1, VoxelGridSpec::preset("openocc_v1"), VolumeFrame::Lidar); });
  return 0;
}
