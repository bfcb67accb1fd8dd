#include "core/formats/lidar_io.hpp"

#include "core/formats/file_io.hpp"

#include <cmath>

namespace occloop {
LidarPointCloud readPcdBin(const std::filesystem::path& path, int dims) {
  if (dims < 3) throw std::invalid_argument("readPcdBin: dims must be at least 3");
  const auto bytes = readFileBytes(path);
  const std::size_t stride = sizeof(float) * dims;
  if (bytes.size() % stride != 0) {
    throw FormatError(path.string() + ": " + std::to_string(bytes.size()) + " bytes is not a whole number of " +
                      std::to_string(dims) + "-float points (truncated?)");
  }
  const std::size_t n = bytes.size() / stride;
  if (n == 0) throw FormatError(path.string() + ": the point cloud is empty (0 bytes)");
  LidarPointCloud cloud;
  cloud.xyz.resize(3, static_cast<Eigen::Index>(n));
  cloud.intensity.resize(n);
  cloud.ring.resize(n);
  const float* f = reinterpret_cast<const float*>(bytes.data());
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = f + i * dims;
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]) || (dims > 3 && !std::isfinite(p[3]))) {
      throw FormatError(path.string() + ": point " + std::to_string(i) + " has a non-finite coordinate or intensity");
    }
    if (dims > 4 && !(p[4] >= 0.0f && p[4] <= 255.0f)) {
      throw FormatError(path.string() + ": point " + std::to_string(i) + " has ring index " + std::to_string(p[4]) +
                        ", outside 0..255");
    }
    cloud.xyz.col(static_cast<Eigen::Index>(i)) << p[0], p[1], p[2];
    cloud.intensity[i] = dims > 3 ? p[3] : 0.0f;
    cloud.ring[i] = dims > 4 ? static_cast<std::uint8_t>(std::lround(p[4])) : 0;
  }
  return cloud;
}

void writePcdBin(const std::filesystem::path& path, const LidarPointCloud& cloud) {
  const std::size_t n = cloud.size();
  if (cloud.intensity.size() != n || cloud.ring.size() != n) {
    throw std::invalid_argument("writePcdBin: intensity/ring sizes do not match the points");
  }
  std::vector<float> buf(n * 5);
  for (std::size_t i = 0; i < n; ++i) {
    float* p = buf.data() + i * 5;
    p[0] = cloud.xyz(0, i);
    p[1] = cloud.xyz(1, i);
    p[2] = cloud.xyz(2, i);
    p[3] = cloud.intensity[i];
    p[4] = static_cast<float>(cloud.ring[i]);
  }
  writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size() * sizeof(float)));
}

std::vector<std::uint8_t> readLidarseg(const std::filesystem::path& path, std::size_t expected_points) {
  const auto bytes = readFileBytes(path);
  if (bytes.size() != expected_points) {
    throw FormatError(path.string() + ": lidarseg has " + std::to_string(bytes.size()) + " labels, the sweep has " +
                      std::to_string(expected_points) + " points");
  }
  return std::vector<std::uint8_t>(bytes.begin(), bytes.end());
}

void writeLidarseg(const std::filesystem::path& path, const std::vector<std::uint8_t>& labels) {
  writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(labels.data()), labels.size()));
}

}  // namespace occloop
