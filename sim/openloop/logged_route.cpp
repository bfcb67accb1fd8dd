#include "sim/openloop/logged_route.hpp"

#include <cmath>

#include "core/geometry/polyline.hpp"

namespace occloop {

std::vector<const nuscenes::SampleData*> lidarChain(const nuscenes::Dataset& ds,
                                                    const std::vector<const nuscenes::Sample*>& samples) {
  std::vector<const nuscenes::SampleData*> keys;
  for (const auto* s : samples) {
    if (const auto* sd = ds.sampleDataOf(*s, "LIDAR_TOP")) keys.push_back(sd);
  }
  if (keys.size() < 2) return keys;
  std::vector<const nuscenes::SampleData*> chain = {keys.front()};
  while (chain.back()->timestamp < keys.back()->timestamp && !chain.back()->next.empty()) {
    const nuscenes::SampleData& next = ds.sampleData(chain.back()->next);
    if (next.timestamp <= chain.back()->timestamp) break;
    chain.push_back(&next);
  }
  return chain.back()->timestamp == keys.back()->timestamp ? chain : keys;
}

std::vector<Eigen::Vector2d> loggedRoute(const std::vector<SE3>& global_from_ego) {
  std::vector<Eigen::Vector2d> path = {global_from_ego.front().translation().head<2>()};
  for (std::size_t i = 1; i < global_from_ego.size(); ++i) {
    const Eigen::Vector2d p = global_from_ego[i].translation().head<2>();
    if ((p - path.back()).norm() > 1e-3) path.push_back(p);
  }
  const double yaw = yawOf(global_from_ego.back().rotation());
  path.push_back(path.back() + kRouteBeyondLog * Eigen::Vector2d(std::cos(yaw), std::sin(yaw)));
  return path;
}

std::vector<Eigen::Vector2d> routeWindow(const std::vector<Eigen::Vector2d>& route, double s_m, const SE3& ego_from_world) {
  std::vector<Eigen::Vector2d> out;
  for (double d = -5.0; d <= 60.0; d += 2.0) {
    const Eigen::Vector2d p = pointAtArcLength(route, s_m + d).xy;
    out.push_back((ego_from_world * Eigen::Vector3d(p.x(), p.y(), 0)).head<2>());
  }
  return out;
}

}  // namespace occloop
