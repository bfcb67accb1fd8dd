#include "sim/sensors/lidar_sim.hpp"

#include <tbb/parallel_for.h>

#include <cmath>

#include "core/math/random.hpp"

namespace occloop {

LidarSweep simulateLidar(const RayScene& scene, const LidarSpec& spec, const SE3& world_from_lidar, std::uint64_t seed) {
  const int beams = spec.beams, steps = spec.azimuth_steps;
  const std::int64_t n = std::int64_t(beams) * steps;
  struct RayResult {
    float x, y, z, intensity;
    std::uint8_t seg;
    int part;
    bool valid;
  };
  std::vector<RayResult> results(static_cast<std::size_t>(n));
  const Eigen::Matrix3d R = world_from_lidar.rotationMatrix();
  const Eigen::Vector3d origin = world_from_lidar.translation();
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, 512), [&](const tbb::blocked_range<std::int64_t>& block) {
    for (std::int64_t r = block.begin(); r != block.end(); ++r) {
      const int beam = static_cast<int>(r / steps), step = static_cast<int>(r % steps);
      Random rng(seed * 0x9e3779b97f4a7c15ULL + static_cast<std::uint64_t>(r));
      RayResult& out = results[r];
      out.valid = false;
      if (rng.bernoulli(spec.dropout)) continue;
      const double elev = (spec.vertical_fov_deg[0] +
                           (spec.vertical_fov_deg[1] - spec.vertical_fov_deg[0]) * beam / std::max(1, beams - 1)) *
                          M_PI / 180.0;
      const double az = 2.0 * M_PI * step / steps;
      const Eigen::Vector3d dir_l(std::cos(elev) * std::cos(az), std::cos(elev) * std::sin(az), std::sin(elev));
      const auto hit = scene.cast(origin, R * dir_l, spec.max_range_m);
      if (!hit) continue;
      // Gaussian range noise (Box-Muller on the ray's own generator).
      const double u1 = std::max(1e-12, rng.uniform()), u2 = rng.uniform();
      const double noise = spec.range_noise_m * std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * M_PI * u2);
      const double range = std::max(0.0, hit->distance + noise);
      const Eigen::Vector3d p = dir_l * range;
      out = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()),
             static_cast<float>(std::clamp(hit->intensity * (1.0 - 0.4 * range / spec.max_range_m), 0.0, 255.0)),
             hit->lidarseg, hit->part, true};
      (void)beam;
    }
  });
  LidarSweep sweep;
  sweep.rays = n;
  std::size_t count = 0;
  for (const auto& r : results) count += r.valid;
  sweep.cloud.xyz.resize(3, static_cast<Eigen::Index>(count));
  sweep.cloud.intensity.reserve(count);
  sweep.cloud.ring.reserve(count);
  sweep.lidarseg.reserve(count);
  sweep.part.reserve(count);
  std::size_t k = 0;
  for (std::int64_t r = 0; r < n; ++r) {
    const RayResult& x = results[r];
    if (!x.valid) continue;
    sweep.cloud.xyz.col(static_cast<Eigen::Index>(k++)) << x.x, x.y, x.z;
    sweep.cloud.intensity.push_back(x.intensity);
    sweep.cloud.ring.push_back(static_cast<std::uint8_t>(r / steps));
    sweep.lidarseg.push_back(x.seg);
    sweep.part.push_back(x.part);
  }
  return sweep;
}

}  // namespace occloop
