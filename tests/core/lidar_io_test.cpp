// LiDAR files: what a sweep or its labels must hold before anything uses them.

#include "core/formats/lidar_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

LidarPointCloud twoPoints() {
  LidarPointCloud c;
  c.xyz.resize(3, 2);
  c.xyz << 1, 2, 3, 4, 5, 6;
  c.intensity = {10.0f, 20.0f};
  c.ring = {0, 31};
  return c;
}

TEST(LidarFiles, RoundTripAPointCloudAndItsLabels) {
  testing::TempDir dir;
  writePcdBin(dir / "a.pcd.bin", twoPoints());
  const LidarPointCloud back = readPcdBin(dir / "a.pcd.bin");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back.xyz(2, 1), 6.0f);
  EXPECT_EQ(back.ring[1], 31);
  writeLidarseg(dir / "a.bin", {24, 17});
  EXPECT_EQ(readLidarseg(dir / "a.bin", 2), (std::vector<std::uint8_t>{24, 17}));
  OCCLOOP_EXPECT_THROW_WITH(readLidarseg(dir / "a.bin", 3), FormatError, "a.bin", "2 labels", "3 points");
}

// An empty file is not an empty scene; a NaN coordinate or a ring index no float rounds to a byte
// is an error naming the file and the point.
TEST(LidarFiles, EmptyFilesAndNonFiniteOrOutOfRangePointsAreRefused) {
  testing::TempDir dir;
  testing::writeText(dir / "empty.pcd.bin", "");
  OCCLOOP_EXPECT_THROW_WITH(readPcdBin(dir / "empty.pcd.bin"), FormatError, "empty.pcd.bin", "empty");
  LidarPointCloud c = twoPoints();
  c.xyz(1, 1) = std::numeric_limits<float>::quiet_NaN();
  writePcdBin(dir / "nan.pcd.bin", c);
  OCCLOOP_EXPECT_THROW_WITH(readPcdBin(dir / "nan.pcd.bin"), FormatError, "nan.pcd.bin", "point 1", "non-finite");
  writePcdBin(dir / "a.pcd.bin", twoPoints());
  std::string bytes = testing::readText(dir / "a.pcd.bin");
  const float ring = 1e9f;
  std::memcpy(bytes.data() + 4 * sizeof(float), &ring, sizeof ring);  // point 0's ring
  testing::writeText(dir / "ring.pcd.bin", bytes);
  OCCLOOP_EXPECT_THROW_WITH(readPcdBin(dir / "ring.pcd.bin"), FormatError, "ring.pcd.bin", "point 0", "ring index",
                            "outside 0..255");
}

}  // namespace
}  // namespace occloop
