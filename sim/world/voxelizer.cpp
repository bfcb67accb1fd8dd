#include "sim/world/voxelizer.hpp"

#include <algorithm>
#include <cmath>

namespace occloop {

void voxelizeParts(const std::vector<WorldPart>& parts, const SE3& volume_from_world, const Eigen::Vector2f& flow,
                   OccupancyVolume& volume) {
  const VoxelGridSpec& spec = volume.spec();
  const bool with_flow = volume.hasFlow();
  for (const WorldPart& part : parts) {
    const Box3D b = part.box.transformed(volume_from_world);
    const auto corners = b.corners();
    const Eigen::Vector3d lo = corners.rowwise().minCoeff(), hi = corners.rowwise().maxCoeff();
    const Eigen::Vector3i i0 = spec.floorIndex(lo).cwiseMax(0);
    const Eigen::Vector3i i1 = spec.floorIndex(hi).cwiseMin(spec.dims - Eigen::Vector3i::Ones());
    if ((i0.array() > i1.array()).any()) continue;
    const Eigen::Matrix3d local_from_volume = b.rotation.conjugate().toRotationMatrix();
    const Eigen::Vector3d half = 0.5 * b.size;
    const Eigen::Vector3d inner = (half.array() - double(part.shell)).matrix();
    for (int z = i0.z(); z <= i1.z(); ++z) {
      for (int y = i0.y(); y <= i1.y(); ++y) {
        for (int x = i0.x(); x <= i1.x(); ++x) {
          const Eigen::Vector3d l = local_from_volume * (spec.centerOf({x, y, z}) - b.center);
          if (std::abs(l.x()) > half.x() || std::abs(l.y()) > half.y() || std::abs(l.z()) > half.z()) continue;
          if (part.shell > 0 && std::abs(l.x()) < inner.x() && std::abs(l.y()) < inner.y() && std::abs(l.z()) < inner.z()) {
            continue;  // inside a shell
          }
          const std::int64_t flat = spec.flatIndex(x, y, z);
          volume.labels()[flat] = part.label;
          if (with_flow) volume.enableFlow()[flat] = flow;
        }
      }
    }
  }
}

namespace {

bool sameGrid(const VoxelGridSpec& a, const VoxelGridSpec& b) {
  return a.min == b.min && a.voxel_size == b.voxel_size && a.dims == b.dims;
}

// An empty volume of the request: `volume` itself, cleared, where it fits; a new one otherwise.
void resetFor(const VoxelizeRequest& r, OccupancyVolume& volume) {
  const bool fits = sameGrid(volume.spec(), r.spec) && volume.frame() == r.frame && volume.scheme() == ClassScheme::OpenOcc &&
                    volume.hasFlow() == r.with_flow && volume.spec().name == r.spec.name;
  if (!fits) {
    volume = OccupancyVolume(r.spec, r.frame, ClassScheme::OpenOcc);
    if (r.with_flow) volume.enableFlow();
    return;
  }
  std::fill(volume.labels().begin(), volume.labels().end(), volume.freeLabel());
  if (r.with_flow) std::fill(volume.enableFlow().begin(), volume.enableFlow().end(), Eigen::Vector2f::Zero());
  volume.dropCameraMask();
  volume.dropLidarMask();
}

}  // namespace

OccupancyVolume voxelize(const World& world, const std::vector<ActorShape>& actors, const VoxelizeRequest& r) {
  OccupancyVolume volume;
  voxelizeInto(world, actors, r, volume);
  return volume;
}

void voxelizeInto(const World& world, const std::vector<ActorShape>& actors, const VoxelizeRequest& r,
                  OccupancyVolume& volume) {
  resetFor(r, volume);
  const VoxelGridSpec& spec = r.spec;
  const SE3 volume_from_world = r.world_from_volume.inverse();
  // Ground: in every column, the voxel whose height range holds the ground plane (z = 0 in the world).
  for (int y = 0; y < spec.dims.y(); ++y) {
    for (int x = 0; x < spec.dims.x(); ++x) {
      const Eigen::Vector3d c = spec.centerOf({x, y, 0});
      // The ground point under the column: solve for z where the world height is 0.
      const Eigen::Vector3d w0 = r.world_from_volume * Eigen::Vector3d(c.x(), c.y(), 0.0);
      const double dz_world = r.world_from_volume.rotate(Eigen::Vector3d::UnitZ()).z();
      const double z_ground = dz_world != 0 ? -w0.z() / dz_world : 0.0;
      const int iz = static_cast<int>(std::floor((z_ground - spec.min.z()) / spec.voxel_size.z()));
      if (iz < 0 || iz >= spec.dims.z()) continue;
      const Eigen::Vector3d g = r.world_from_volume * Eigen::Vector3d(c.x(), c.y(), z_ground);
      volume.setLabel(x, y, iz, world.ground.at(g.x(), g.y()));
    }
  }
  // Static objects, then actors (whose parts win where they overlap).
  const Eigen::Vector3d lo = spec.min, hi = spec.max();
  auto nearby = [&](const Box3D& world_box) {
    const Eigen::Vector3d c = volume_from_world * world_box.center;
    const double reach = 0.5 * world_box.size.norm();
    return (c.array() + reach >= lo.array()).all() && (c.array() - reach <= hi.array()).all();
  };
  std::vector<WorldPart> near_parts;
  for (const auto& o : world.objects) {
    for (const auto& p : o.parts) {
      if (nearby(p.box)) near_parts.push_back(p);
    }
  }
  voxelizeParts(near_parts, volume_from_world, Eigen::Vector2f::Zero(), volume);
  for (const auto& a : actors) {
    const Eigen::Vector3d v = volume_from_world.rotate(a.velocity);
    std::vector<WorldPart> parts;
    for (const auto& p : a.parts) {
      if (nearby(p.box)) parts.push_back(p);
    }
    voxelizeParts(parts, volume_from_world, Eigen::Vector2f(static_cast<float>(v.x()), static_cast<float>(v.y())),
                  volume);
  }
}

}  // namespace occloop
