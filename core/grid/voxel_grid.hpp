#pragma once
// Regular voxel grids (reference.md section 1).
//
// Index (x, y, z) counts voxels from the grid's minimum corner. The flat index is the OpenOcc v1
// one, flat = z * (nx * ny) + y * nx + x, and is also the order of OccupancyVolume's storage.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace occloop {

struct VoxelGridSpec {
  std::string name = "custom";  // a preset name, or "custom"
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d voxel_size = Eigen::Vector3d::Ones();
  Eigen::Vector3i dims = Eigen::Vector3i::Ones();

  // Presets: "openocc_v1" (0.5 m, [-50,50]^2 x [-5,3], LiDAR frame), "openocc_v1_0.25" (the same
  // range at 0.25 m, the paper's voxel-size study), "occ3d" and "openocc_v2"
  // (0.4 m, [-40,40]^2 x [-1,5.4], ego frame). Throws std::invalid_argument listing the names.
  static VoxelGridSpec preset(const std::string& name);
  static std::vector<std::string> presetNames();
  // A grid of `dims` voxels of `voxel_size` starting at `min`.
  static VoxelGridSpec fromRange(const Eigen::Vector3d& min, const Eigen::Vector3d& max,
                                 const Eigen::Vector3d& voxel_size, std::string name = "custom");

  Eigen::Vector3d max() const { return min + voxel_size.cwiseProduct(dims.cast<double>()); }
  std::int64_t numVoxels() const { return std::int64_t(dims.x()) * dims.y() * dims.z(); }
  bool contains(const Eigen::Vector3i& index) const {
    return (index.array() >= 0).all() && (index.array() < dims.array()).all();
  }
  // The voxel holding point p (half-open cells [min, min + size)); nullopt outside the grid.
  std::optional<Eigen::Vector3i> indexOf(const Eigen::Vector3d& p) const;
  // Unchecked floor index of p (may lie outside the grid).
  Eigen::Vector3i floorIndex(const Eigen::Vector3d& p) const;
  Eigen::Vector3d centerOf(const Eigen::Vector3i& index) const {
    return min + voxel_size.cwiseProduct(index.cast<double>() + Eigen::Vector3d::Constant(0.5));
  }
  std::int64_t flatIndex(int x, int y, int z) const {
    return std::int64_t(z) * dims.x() * dims.y() + std::int64_t(y) * dims.x() + x;
  }
  std::int64_t flatIndex(const Eigen::Vector3i& i) const { return flatIndex(i.x(), i.y(), i.z()); }
  Eigen::Vector3i unflatten(std::int64_t flat) const;

  bool sameGrid(const VoxelGridSpec& other, double tol = 1e-9) const;
  std::string describe() const;
};

// The ST-P3 / UniAD planning BEV: +-50 m at 0.5 m, 200 x 200, first cell centre at -49.75.
// Cell (i, j): i along x, j along y, in the frame of the current key frame.
struct BevGridSpec {
  double min_x = -50.0;
  double min_y = -50.0;
  double resolution = 0.5;
  int nx = 200;
  int ny = 200;

  static BevGridSpec stp3() { return {}; }
  double maxX() const { return min_x + resolution * nx; }
  double maxY() const { return min_y + resolution * ny; }
  Eigen::Vector2d centerOf(int i, int j) const {
    return {min_x + (i + 0.5) * resolution, min_y + (j + 0.5) * resolution};
  }
  std::optional<Eigen::Vector2i> cellOf(const Eigen::Vector2d& p) const;
  std::int64_t numCells() const { return std::int64_t(nx) * ny; }
  std::int64_t flatIndex(int i, int j) const { return std::int64_t(j) * nx + i; }
};

}  // namespace occloop
