#include "core/formats/occupancy_io.hpp"

#include <gtest/gtest.h>

#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

// Class counts listed in shared/fixtures/occ3d-1frame/README.md.
const std::vector<std::int64_t> kFixtureCounts = {169, 82, 0, 974, 1749, 0, 83, 0, 0,
                                                  0,   0,  8433, 0, 2610, 1007, 5286, 18699, 600908};

TEST(Occ3d, FixtureClassCountsAndMasks) {
  const auto dir = testing::fixture("occ3d-1frame");
  if (!dir) GTEST_SKIP() << testing::fixtureMissingMessage("occ3d-1frame");
  const OccupancyVolume v = readOcc3d(*dir / "labels.npz");
  EXPECT_EQ(v.scheme(), ClassScheme::Occ3D);
  EXPECT_EQ(v.frame(), VolumeFrame::Ego);
  EXPECT_TRUE(v.spec().sameGrid(VoxelGridSpec::preset("occ3d")));
  EXPECT_EQ(v.classCounts(), kFixtureCounts);
  ASSERT_TRUE(v.hasCameraMask());
  ASSERT_TRUE(v.hasLidarMask());
  EXPECT_EQ(std::count(v.cameraMask().begin(), v.cameraMask().end(), 1), 43355);
  EXPECT_EQ(std::count(v.lidarMask().begin(), v.lidarMask().end(), 1), 56601);
}

TEST(Occ3d, FixtureIsIndexedXYZ) {
  const auto dir = testing::fixture("occ3d-1frame");
  if (!dir) GTEST_SKIP() << testing::fixtureMissingMessage("occ3d-1frame");
  const OccupancyVolume v = readOcc3d(*dir / "labels.npz");
  // The raw array is [x][y][z]: check one occupied element against the volume's accessor.
  const NpyArray raw = readNpz(*dir / "labels.npz").at("semantics");
  const auto values = raw.toVector<std::uint8_t>();
  int checked = 0;
  for (std::size_t i = 0; i < values.size() && checked < 50; i += 997) {
    const int x = static_cast<int>(i / (200 * 16)), y = static_cast<int>((i / 16) % 200), z = static_cast<int>(i % 16);
    EXPECT_EQ(v.label(x, y, z), values[i]);
    ++checked;
  }
  // The driveable surface lies in the lowest layers, under the ego.
  const auto counts = [&](int z) {
    int n = 0;
    for (int x = 0; x < 200; ++x) {
      for (int y = 0; y < 200; ++y) n += v.label(x, y, z) == 11;
    }
    return n;
  };
  EXPECT_GT(counts(0) + counts(1) + counts(2), counts(10) + counts(11) + counts(12));
}

TEST(Occ3d, RoundTripsThroughOpenOccV1) {
  const auto dir = testing::fixture("occ3d-1frame");
  if (!dir) GTEST_SKIP() << testing::fixtureMissingMessage("occ3d-1frame");
  testing::TempDir tmp;
  const OccupancyVolume occ3d = readOcc3d(*dir / "labels.npz");
  std::int64_t unmapped = -1;
  const OccupancyVolume openocc = occ3d.withScheme(ClassScheme::OpenOcc, &unmapped);
  EXPECT_EQ(unmapped, 169);  // the 'others' voxels
  const auto files = writeOpenOccV1(tmp / "scene-x" / "000", openocc);
  OpenOccIndex index;
  index.spec = openocc.spec();
  index.frame = openocc.frame();
  index.entries.push_back({"scene-x", "tok", "scene-x/000_occ.npy", "", "scene-x/000_occ_invalid.npy"});
  writeOpenOccIndex(tmp / "index.json", index);

  OccFormat detected;
  const OccupancyVolume v1 = readOccupancyFile(tmp / "index.json", &detected);
  EXPECT_EQ(detected, OccFormat::OpenOccV1);
  EXPECT_TRUE(v1.spec().sameGrid(VoxelGridSpec::preset("occ3d")));  // the grid travelled in the index
  EXPECT_EQ(v1.frame(), VolumeFrame::Ego);
  const OccupancyVolume back = v1.withScheme(ClassScheme::Occ3D);
  std::int64_t differ = 0, others = 0;
  for (std::size_t i = 0; i < occ3d.labels().size(); ++i) {
    if (occ3d.labels()[i] == occ3d::kOthers) {
      ++others;
      EXPECT_EQ(back.labels()[i], occ3d::kFree);
    } else {
      differ += occ3d.labels()[i] != back.labels()[i];
    }
  }
  EXPECT_EQ(others, 169);
  EXPECT_EQ(differ, 0);
  ASSERT_TRUE(back.hasCameraMask());
  EXPECT_EQ(back.cameraMask(), occ3d.cameraMask());

  // Writing Occ3D again gives the original semantics for every label but 'others'.
  writeOcc3d(tmp / "labels.npz", back);
  const OccupancyVolume again = readOcc3d(tmp / "labels.npz");
  auto counts = kFixtureCounts;
  counts[occ3d::kFree] += counts[occ3d::kOthers];
  counts[occ3d::kOthers] = 0;
  EXPECT_EQ(again.classCounts(), counts);
}

TEST(OpenOccV1, SparseFilesFollowTheReference) {
  testing::TempDir tmp;
  OccupancyVolume v(VoxelGridSpec::preset("openocc_v1"), VolumeFrame::Lidar, ClassScheme::OpenOcc);
  v.setLabel(3, 7, 2, openocc::kCar);
  v.setLabel(199, 199, 15, openocc::kVegetation);
  auto& flow = v.enableFlow();
  flow[v.spec().flatIndex(3, 7, 2)] = {1.5f, -0.5f};
  auto& mask = v.enableCameraMask(1);
  mask[12345] = 0;
  writeOpenOccV1(tmp / "000", v);
  const NpyArray occ = readNpy(tmp / "000_occ.npy");
  ASSERT_EQ(occ.shape, (std::vector<std::size_t>{2, 2}));
  EXPECT_EQ(occ.dtype, DType::I32);
  const auto rows = occ.toVector<std::int64_t>();
  EXPECT_EQ(rows[0], 2 * 40000 + 7 * 200 + 3);
  EXPECT_EQ(rows[1], openocc::kCar);
  EXPECT_EQ(readNpy(tmp / "000_occ_invalid.npy").toVector<std::int64_t>(), std::vector<std::int64_t>{12345});
  const OccupancyVolume back = readOpenOccV1(tmp / "000_occ.npy", VoxelGridSpec::preset("openocc_v1"));
  EXPECT_EQ(back.labels(), v.labels());
  EXPECT_EQ(back.flow()[v.spec().flatIndex(3, 7, 2)], Eigen::Vector2f(1.5f, -0.5f));
  EXPECT_EQ(back.cameraMask(), v.cameraMask());

  // A row outside the grid is an error naming the file and the row.
  writeNpy(tmp / "bad_occ.npy", NpyArray::from<std::int64_t>({1, 2}, std::vector<std::int64_t>{640000, 1}));
  OCCLOOP_EXPECT_THROW_WITH(readOpenOccV1(tmp / "bad_occ.npy", VoxelGridSpec::preset("openocc_v1")), FormatError,
                            "bad_occ.npy", "row 0", "outside the grid");
}

TEST(OpenOccV2, RoundTripWithFlow) {
  testing::TempDir tmp;
  OccupancyVolume v(VoxelGridSpec::preset("openocc_v2"), VolumeFrame::Ego, ClassScheme::OpenOcc);
  v.setLabel(10, 20, 3, openocc::kBus);
  v.enableFlow()[v.spec().flatIndex(10, 20, 3)] = {4.0f, 0.25f};
  writeOpenOccV2(tmp / "labels.npz", v);
  OccFormat detected;
  const OccupancyVolume back = readOccupancyFile(tmp / "labels.npz", &detected);
  EXPECT_EQ(detected, OccFormat::OpenOccV2);
  EXPECT_EQ(back.labels(), v.labels());
  EXPECT_EQ(back.flow(), v.flow());
  // Wrong shapes are reported with the member name.
  NpzArchive bad;
  bad["semantics"] = NpyArray::from<std::uint8_t>({10, 10}, std::vector<std::uint8_t>(100, 0));
  bad["flow"] = NpyArray::from<float>({1}, std::vector<float>{0});
  writeNpz(tmp / "bad.npz", bad);
  OCCLOOP_EXPECT_THROW_WITH(readOccupancyFile(tmp / "bad.npz"), FormatError, "bad.npz:semantics", "expected shape");
}

TEST(OpenOccIndex, ReadsThePublishedLayout) {
  testing::TempDir tmp;
  testing::writeText(tmp / "occ_gt_val.json",
                     R"({"scene-0103": {"tok1": {"occ_path": "scene-0103/000_occ.npy",
                          "flow_path": "scene-0103/000_flow.npy", "invalid_path": "scene-0103/000_occ_invalid.npy"}}})");
  const OpenOccIndex idx = readOpenOccIndex(tmp / "occ_gt_val.json");
  ASSERT_EQ(idx.entries.size(), 1u);
  EXPECT_EQ(idx.entries[0].scene, "scene-0103");
  EXPECT_EQ(idx.entries[0].flow, "scene-0103/000_flow.npy");
  EXPECT_TRUE(idx.spec.sameGrid(VoxelGridSpec::preset("openocc_v1")));
  EXPECT_EQ(idx.frame, VolumeFrame::Lidar);
}

// An index's grid and frame are checked: a bad frame, a zero or non-finite voxel, a dims entry
// that no grid has, a key twice.
TEST(OpenOccIndex, MalformedGridFrameAndDuplicateKeysAreErrors) {
  testing::TempDir tmp;
  const std::string scenes = R"("scenes": {"s": {"t": "s/0.npy"}})";
  const auto index = [&](const std::string& name, const std::string& head) {
    testing::writeText(tmp / name, "{" + head + ", " + scenes + "}");
    return readOpenOccIndex(tmp / name);
  };
  const std::string grid = R"("grid": {"min": [-50, -50, -5], "voxel_size": [0.5, 0.5, 0.5], "dims": )";
  OCCLOOP_EXPECT_THROW_WITH(index("a.json", R"("frame": "`lidar")"), FormatError, "a.json", "unknown volume frame");
  OCCLOOP_EXPECT_THROW_WITH(index("b.json", R"("frame": 3)"), FormatError, "b.json", "'frame' is 3");
  OCCLOOP_EXPECT_THROW_WITH(index("c.json", grid + "[200, 200, 1e300]}"), FormatError, "c.json", "axis 2", "dims 1 .. 4096");
  OCCLOOP_EXPECT_THROW_WITH(index("d.json", R"("grid": {"min": [0, 0, 0], "voxel_size": [0, 1, 1], "dims": [1, 1, 1]})"),
                            FormatError, "d.json", "axis 0", "voxel_size > 0");
  OCCLOOP_EXPECT_THROW_WITH(index("e.json", R"("frame": "ego", "frame": "lidar")"), FormatError, "e.json",
                            "key 'frame' appears twice");
  EXPECT_EQ(index("f.json", grid + "[200, 200, 16]}").spec.dims[2], 16);
}

}  // namespace
}  // namespace occloop
