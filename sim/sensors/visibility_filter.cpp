#include "sim/sensors/visibility_filter.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/math/hash.hpp"
#include "core/grid/camera_visibility.hpp"
#include "sim/sensors/lidar_sim.hpp"
#include "sim/sensors/ray_caster.hpp"
#include "sim/world/voxelizer.hpp"

namespace occloop {
namespace {

double reachXY(const Box3D& b) { return 0.5 * b.size.head<2>().norm(); }

}  // namespace

VisibilityFilter::VisibilityFilter(const World& world, SensorRig rig, VisibilityParams params)
    : world_(world), rig_(std::move(rig)), params_(std::move(params)) {
  if (params_.min_lidar_points < 1) throw std::invalid_argument("visibility: min_lidar_points must be >= 1");
  if (params_.pixel_stride < 1) throw std::invalid_argument("visibility: pixel_stride must be >= 1");
  if (!(params_.camera_range_m > 0)) throw std::invalid_argument("visibility: camera_range_m must be > 0");
  for (const auto& c : rig_.cameras) cameras_.push_back(c.camera(1.0));
  if (params_.occupancy_level != "voxel" && params_.occupancy_level != "object") {
    throw std::invalid_argument("visibility: occupancy_level '" + params_.occupancy_level + "' (known: voxel, object)");
  }
  for (std::size_t o = 0; o < world_.objects.size(); ++o) {
    for (const auto& p : world_.objects[o].parts) {
      static_parts_.push_back(p);
      static_reach_.push_back(reachXY(p.box));
      static_object_.push_back(o);
    }
  }
}

VisibilityStats VisibilityFilter::apply(Observation& o, const std::vector<ActorShape>& shapes) const {
  VisibilityStats stats;
  o.ego_from_lidar = rig_.lidar.egoFromLidar();
  if (params_.boxes) stats.boxes_dropped = dropUnseenBoxes(o, shapes, stats.lidar_points);
  if (params_.occupancy && o.gt_occupancy) {
    stats.voxels_freed = freeUnseenVoxels(*o.gt_occupancy, o.ego_from_occupancy.inverse(), o.global_from_ego, shapes);
  }
  return stats;
}

int VisibilityFilter::dropUnseenBoxes(Observation& o, const std::vector<ActorShape>& shapes, std::int64_t& points) const {
  const SE3 world_from_lidar = o.global_from_ego * o.ego_from_lidar;
  // The scene within the LiDAR's reach: static parts near the ego and every actor's parts.
  const Eigen::Vector2d origin = world_from_lidar.translation().head<2>();
  const double reach = rig_.lidar.max_range_m;
  std::vector<WorldPart> parts;
  for (std::size_t i = 0; i < static_parts_.size(); ++i) {
    if ((static_parts_[i].box.center.head<2>() - origin).norm() <= reach + static_reach_[i]) parts.push_back(static_parts_[i]);
  }
  for (const auto& s : shapes) parts.insert(parts.end(), s.parts.begin(), s.parts.end());
  const RayScene scene(std::move(parts), &world_.ground);
  const LidarSweep sweep = simulateLidar(scene, rig_.lidar, world_from_lidar, fnv1a64(o.sample_token));
  points = static_cast<std::int64_t>(sweep.cloud.size());
  const Eigen::Matrix3Xd in_ego = o.ego_from_lidar.transformPoints(sweep.cloud.xyz.cast<double>());

  const auto seen = [&](const Box3D& box) {
    const double r2 = reachXY(box) * reachXY(box);
    int n = 0;
    for (Eigen::Index i = 0; i < in_ego.cols() && n < params_.min_lidar_points; ++i) {
      const Eigen::Vector3d p = in_ego.col(i);
      if ((p.head<2>() - box.center.head<2>()).squaredNorm() <= r2 && box.contains(p)) ++n;
    }
    return n >= params_.min_lidar_points;
  };
  const std::size_t before = o.gt_boxes.size();
  std::erase_if(o.gt_boxes, [&](const Box3D& b) { return !seen(b); });
  return static_cast<int>(before - o.gt_boxes.size());
}

void VisibilityFilter::keepSeenObjects(const OccupancyVolume& volume, const SE3& volume_from_world,
                                       const std::vector<ActorShape>& shapes, std::vector<std::uint8_t>& keep) const {
  const VoxelGridSpec& spec = volume.spec();
  const auto& labels = volume.labels();
  const std::vector<std::uint8_t>& seen = volume.cameraMask();
  const std::uint8_t free = volume.freeLabel();
  const auto nearVolume = [&](const Box3D& b) {
    const Eigen::Vector3d c = volume_from_world * b.center;
    const double reach = 0.5 * b.size.norm();
    return (c.array() + reach >= spec.min.array()).all() && (c.array() - reach <= spec.max().array()).all();
  };
  std::vector<std::int64_t> voxels;
  const auto keepIfSeen = [&] {
    const bool any = std::any_of(voxels.begin(), voxels.end(), [&](std::int64_t v) { return seen[v] && labels[v] != free; });
    if (any) {
      for (const std::int64_t v : voxels) keep[v] = 1;
    }
    voxels.clear();
  };
  const auto add = [&](const WorldPart& part) {
    if (!nearVolume(part.box)) return;
    const auto mine = overlappedVoxels(part, volume_from_world, spec);
    voxels.insert(voxels.end(), mine.begin(), mine.end());
  };
  for (const auto& shape : shapes) {
    for (const auto& part : shape.parts) add(part);
    keepIfSeen();
  }
  for (std::size_t i = 0; i < static_parts_.size();) {  // an object's parts are consecutive
    const std::size_t object = static_object_[i];
    for (; i < static_parts_.size() && static_object_[i] == object; ++i) add(static_parts_[i]);
    keepIfSeen();
  }
}

std::int64_t VisibilityFilter::freeUnseenVoxels(OccupancyVolume& volume, const SE3& volume_from_ego, const SE3& world_from_ego,
                                                const std::vector<ActorShape>& shapes) const {
  volume.dropCameraMask();  // a recycled volume's mask belongs to an earlier observation
  markCameraVisibility(volume, cameras_, volume_from_ego, params_.pixel_stride, params_.camera_range_m);
  std::vector<std::uint8_t> keep = volume.cameraMask();
  if (params_.occupancy_level == "object") keepSeenObjects(volume, volume_from_ego * world_from_ego.inverse(), shapes, keep);
  auto& labels = volume.labels();
  const std::uint8_t free = volume.freeLabel();
  std::vector<Eigen::Vector2f>* flow = volume.hasFlow() ? &volume.enableFlow() : nullptr;
  std::int64_t freed = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (keep[i] || labels[i] == free) continue;
    labels[i] = free;
    if (flow) (*flow)[i] = Eigen::Vector2f::Zero();
    ++freed;
  }
  return freed;
}

}  // namespace occloop
