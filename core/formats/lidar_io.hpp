#pragma once
// nuScenes LiDAR files: `.pcd.bin` (float32 x 5 per point: x, y, z, intensity, ring, sensor frame)
// and lidarseg `.bin` (one uint8 category index per point).

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/formats/npy.hpp"  // FormatError

namespace occloop {

struct LidarPointCloud {
  Eigen::Matrix3Xf xyz;                // sensor frame (m)
  std::vector<float> intensity;        // 0-255 in nuScenes
  std::vector<std::uint8_t> ring;      // 0-31 for LIDAR_TOP
  std::size_t size() const { return static_cast<std::size_t>(xyz.cols()); }
};

// `dims` is the number of floats per point (5 for nuScenes LIDAR_TOP, 4 for some exports).
LidarPointCloud readPcdBin(const std::filesystem::path& path, int dims = 5);
void writePcdBin(const std::filesystem::path& path, const LidarPointCloud& cloud);

std::vector<std::uint8_t> readLidarseg(const std::filesystem::path& path, std::size_t expected_points);
void writeLidarseg(const std::filesystem::path& path, const std::vector<std::uint8_t>& labels);

}  // namespace occloop
