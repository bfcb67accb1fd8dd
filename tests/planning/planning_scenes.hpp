#pragma once
// Small scenes built in the tests: boxes and occupancy volumes in the ego frame.

#include "perception/scene/scene_estimate.hpp"
#include "planning/core/planning_input.hpp"
#include "planning/core/trajectory.hpp"
#include "planning/costs/footprint.hpp"
#include "planning/raster/rasterizer.hpp"

namespace occloop::testing {

inline Box3D carBox(double x, double y, double yaw = 0.0, const std::string& category = "vehicle.car") {
  Box3D b;
  b.center = {x, y, 0.8};
  b.size = {4.5, 1.9, 1.6};
  b.rotation = quaternionFromYaw(yaw);
  b.category = category;
  b.velocity = Eigen::Vector3d::Zero();
  return b;
}

// An ego-frame volume on the ST-P3 BEV footprint: 0.5 m voxels over [-50, 50]^2 x [-1, 7] m.
inline OccupancyVolume egoVolume() {
  return OccupancyVolume(VoxelGridSpec::fromRange({-50, -50, -1}, {50, 50, 7}, {0.5, 0.5, 0.5}, "test_ego"),
                         VolumeFrame::Ego, ClassScheme::OpenOcc);
}

// Fills the voxels whose centres lie in the axis-aligned box [lo, hi].
inline void fillVoxels(OccupancyVolume& v, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::uint8_t label) {
  const auto& s = v.spec();
  for (int z = 0; z < s.dims.z(); ++z) {
    for (int y = 0; y < s.dims.y(); ++y) {
      for (int x = 0; x < s.dims.x(); ++x) {
        const Eigen::Vector3d c = s.centerOf({x, y, z});
        if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) v.setLabel(x, y, z, label);
      }
    }
  }
}

// Cells of `layer` under the ego footprint along a trajectory (0 = the trajectory stays clear).
inline float footprintOverlap(const std::vector<float>& layer, const BevGridSpec& g, const Trajectory& t) {
  const LayerPrefixSum p(layer.data(), g);
  float total = 0;
  for (const auto& q : t.points) total += p.sum(footprintRect(EgoFootprint{}, q.x, q.y, q.yaw));
  return total;
}

// The boxes rasterized on the ST-P3 grid, the ego at `speed`, and a straight route centreline
// along +x from -5 m to 60 m.
inline PlanningInput straightRoad(const std::vector<Box3D>& boxes, double speed) {
  SceneEstimate s;
  s.boxes = boxes;
  PlanningInput in;
  in.ego.speed = speed;
  in.bev = makeRasterizer("boxes")->rasterize(s, BevGridSpec::stp3());
  for (double x = -5.0; x <= 60.0; x += 2.0) in.route_centreline.push_back({x, 0.0});
  return in;
}

// A BEV layer with the boxes filled (at their t = 0 positions).
inline std::vector<float> boxLayer(const std::vector<Box3D>& boxes) {
  SceneEstimate s;
  s.boxes = boxes;
  RasterizerParams p;
  p.classes = "all";
  const BevLayers b = makeRasterizer("boxes", p)->rasterize(s, BevGridSpec::stp3());
  return std::vector<float>(b.obstacle.begin(), b.obstacle.begin() + b.cells());
}

}  // namespace occloop::testing
