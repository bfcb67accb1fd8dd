#pragma once
// A simulated LIDAR_TOP: 32 beams evenly over the vertical field of view, a full revolution in
// `azimuth_steps` steps (about 34k rays a sweep, as nuScenes), range noise and dropout, intensity
// by material and distance, and the lidarseg category of what each point hit. Rays run in
// parallel (TBB); every ray draws from its own generator seeded by (seed, ray index), so a sweep
// is the same for any thread count.

#include <cstdint>
#include <vector>

#include "core/formats/lidar_io.hpp"
#include "sim/sensors/ray_caster.hpp"
#include "sim/sensors/sensor_rig.hpp"

namespace occloop {

struct LidarSweep {
  LidarPointCloud cloud;              // LiDAR frame
  std::vector<std::uint8_t> lidarseg;  // per point, nuScenes category index
  std::vector<int> part;              // per point, the scene part hit (-1 = ground)
  std::int64_t rays = 0;
};

LidarSweep simulateLidar(const RayScene& scene, const LidarSpec& spec, const SE3& world_from_lidar, std::uint64_t seed);

}  // namespace occloop
