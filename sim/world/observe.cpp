#include "sim/world/observe.hpp"

#include "perception/scene/map_raster.hpp"
#include "sim/world/voxelizer.hpp"

namespace occloop {
namespace {

// A walker of the world as the actor SUMO would report.
ActorState walkerState(const Walker& w, double t) {
  ActorState a;
  a.id = w.id;
  a.kind = ActorKind::Person;
  a.vehicle_class = "pedestrian";
  Eigen::Vector2d p, v;
  w.poseAt(t, p, a.yaw, v);
  a.center = Eigen::Vector3d(p.x(), p.y(), 0);
  a.speed = v.norm();
  a.length = 0.3;
  a.width = 0.5;
  a.height = 1.75;
  return a;
}

Box3D toEgo(const Box3D& world_box, const SE3& ego_from_world, const Eigen::Vector3d& world_velocity) {
  Box3D b = world_box.transformed(ego_from_world);
  b.velocity = ego_from_world.rotation() * world_velocity;
  return b;
}

// A sensing range: every column of an ego-frame volume whose centre lies farther than `range` from
// the ego becomes free.
void clearBeyond(OccupancyVolume& v, double range) {
  const VoxelGridSpec& spec = v.spec();
  for (int y = 0; y < spec.dims.y(); ++y) {
    for (int x = 0; x < spec.dims.x(); ++x) {
      if (spec.centerOf({x, y, 0}).head<2>().norm() <= range) continue;
      for (int z = 0; z < spec.dims.z(); ++z) v.labels()[spec.flatIndex(x, y, z)] = v.freeLabel();
    }
  }
}

}  // namespace

std::vector<ActorShape> sceneShapes(const World& world, const std::vector<ActorState>& actors, double time_s,
                                    const std::string& ego_id) {
  return sceneShapes(world.walkers, actors, time_s, ego_id);
}

std::vector<ActorShape> sceneShapes(const std::vector<Walker>& walkers, const std::vector<ActorState>& actors,
                                    double time_s, const std::string& ego_id) {
  std::vector<ActorShape> shapes;
  for (const auto& a : actors) {
    if (a.id != ego_id && !isStandIn(a)) shapes.push_back(actorShape(a));
  }
  for (const Walker& w : walkers) shapes.push_back(actorShape(walkerState(w, time_s)));
  return shapes;
}

Observation observe(const World& world, const nuscenes::MapExpansion& map, const std::vector<ActorShape>& shapes,
                    const EgoObservation& ego, const ObserveParams& params) {
  return observe(world, map, shapes, ego, params, OccupancyVolume{});
}

Observation observe(const World& world, const nuscenes::MapExpansion& map, const std::vector<ActorShape>& shapes,
                    const EgoObservation& ego, const ObserveParams& params, OccupancyVolume&& recycled) {
  Observation o;
  o.scene = ego.scene;
  o.sample_token = ego.scene + "/" + std::to_string(ego.timestamp_us);
  o.timestamp_us = ego.timestamp_us;
  o.global_from_ego = ego.world_from_ego;
  o.ego = ego.state;
  o.route = ego.route;
  const SE3 ego_from_world = ego.world_from_ego.inverse();
  const Eigen::Vector2d ego_xy = ego.world_from_ego.translation().head<2>();
  const auto inRange = [&](const Box3D& b) { return (b.center.head<2>() - ego_xy).norm() <= params.box_range_m; };
  for (const auto& s : shapes) {
    const Box3D box = s.annotation(params.annotation);
    if (!inRange(box)) continue;
    Box3D b = toEgo(box, ego_from_world, s.velocity);
    b.category = s.category;
    o.gt_boxes.push_back(b);
  }
  for (const auto& obj : world.objects) {
    if (!obj.annotation || !inRange(*obj.annotation)) continue;
    Box3D b = toEgo(*obj.annotation, ego_from_world, Eigen::Vector3d::Zero());
    b.category = obj.category;
    o.gt_boxes.push_back(b);
  }
  if (params.occupancy) {
    VoxelizeRequest req;
    req.spec = VoxelGridSpec::preset(params.occupancy_grid);
    req.frame = VolumeFrame::Ego;
    req.world_from_volume = ego.world_from_ego;
    OccupancyVolume volume = std::move(recycled);
    voxelizeInto(world, shapes, req, volume);
    o.gt_occupancy = std::move(volume);
    o.ego_from_occupancy = SE3();
    if (params.occupancy_range_m > 0) clearBeyond(*o.gt_occupancy, params.occupancy_range_m);
  }
  o.map = rasterizeMap(map, ego.world_from_ego, BevGridSpec::stp3());
  if (!ego.stop_walls.empty()) {
    o.map->stop_wall.assign(static_cast<std::size_t>(o.map->grid.numCells()), 0.f);
    for (const auto& ring : ego.stop_walls) {
      std::vector<Eigen::Vector2d> local;
      for (const auto& p : ring) local.push_back((ego_from_world * Eigen::Vector3d(p.x(), p.y(), 0.0)).head<2>());
      fillPolygon(o.map->stop_wall, o.map->grid, local, 1.f);
    }
  }
  return o;
}

}  // namespace occloop
