#include "core/grid/voxel_grid.hpp"

#include <fmt/format.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace occloop {

VoxelGridSpec VoxelGridSpec::fromRange(const Eigen::Vector3d& min, const Eigen::Vector3d& max,
                                       const Eigen::Vector3d& voxel_size, std::string name) {
  if ((voxel_size.array() <= 0).any()) throw std::invalid_argument("voxel size must be positive");
  if ((max.array() <= min.array()).any()) throw std::invalid_argument("grid range max must exceed min");
  VoxelGridSpec spec;
  spec.name = std::move(name);
  spec.min = min;
  spec.voxel_size = voxel_size;
  for (int a = 0; a < 3; ++a) {
    spec.dims[a] = static_cast<int>(std::lround((max[a] - min[a]) / voxel_size[a]));
  }
  return spec;
}

VoxelGridSpec VoxelGridSpec::preset(const std::string& name) {
  if (name == "openocc_v1") {
    return fromRange({-50, -50, -5}, {50, 50, 3}, {0.5, 0.5, 0.5}, name);
  }
  if (name == "openocc_v1_0.25") {  // the OccNet paper's voxel-size study
    return fromRange({-50, -50, -5}, {50, 50, 3}, {0.25, 0.25, 0.25}, name);
  }
  if (name == "occ3d" || name == "openocc_v2") {
    return fromRange({-40, -40, -1}, {40, 40, 5.4}, {0.4, 0.4, 0.4}, name);
  }
  const std::string known = fmt::format("{}", fmt::join(presetNames(), ", "));
  throw std::invalid_argument("unknown voxel grid preset '" + name + "' (known: " + known + ")");
}

std::vector<std::string> VoxelGridSpec::presetNames() { return {"openocc_v1", "openocc_v1_0.25", "occ3d", "openocc_v2"}; }

Eigen::Vector3i VoxelGridSpec::floorIndex(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d f = (p - min).cwiseQuotient(voxel_size);
  return Eigen::Vector3i(static_cast<int>(std::floor(f.x())), static_cast<int>(std::floor(f.y())),
                         static_cast<int>(std::floor(f.z())));
}

std::optional<Eigen::Vector3i> VoxelGridSpec::indexOf(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) return std::nullopt;
  const Eigen::Vector3i i = floorIndex(p);
  if (!contains(i)) return std::nullopt;
  return i;
}

Eigen::Vector3i VoxelGridSpec::unflatten(std::int64_t flat) const {
  const std::int64_t plane = std::int64_t(dims.x()) * dims.y();
  const int z = static_cast<int>(flat / plane);
  const std::int64_t rest = flat % plane;
  return Eigen::Vector3i(static_cast<int>(rest % dims.x()), static_cast<int>(rest / dims.x()), z);
}

bool VoxelGridSpec::sameGrid(const VoxelGridSpec& o, double tol) const {
  return dims == o.dims && (min - o.min).cwiseAbs().maxCoeff() <= tol &&
         (voxel_size - o.voxel_size).cwiseAbs().maxCoeff() <= tol;
}

std::string VoxelGridSpec::describe() const {
  std::ostringstream s;
  const Eigen::Vector3d mx = max();
  s << name << ": " << dims.x() << " x " << dims.y() << " x " << dims.z() << " voxels of " << voxel_size.x()
    << " x " << voxel_size.y() << " x " << voxel_size.z() << " m over [" << min.x() << "," << mx.x() << "] x ["
    << min.y() << "," << mx.y() << "] x [" << min.z() << "," << mx.z() << "]";
  return s.str();
}

std::optional<Eigen::Vector2i> BevGridSpec::cellOf(const Eigen::Vector2d& p) const {
  if (!p.allFinite()) return std::nullopt;
  const int i = static_cast<int>(std::floor((p.x() - min_x) / resolution));
  const int j = static_cast<int>(std::floor((p.y() - min_y) / resolution));
  if (i < 0 || j < 0 || i >= nx || j >= ny) return std::nullopt;
  return Eigen::Vector2i(i, j);
}

}  // namespace occloop
