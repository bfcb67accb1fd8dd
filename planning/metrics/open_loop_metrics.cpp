#include "planning/metrics/open_loop_metrics.hpp"

#include <cmath>
#include <stdexcept>

namespace occloop {

std::vector<Eigen::Vector2d> lidarOriginTrack(const Trajectory& t, const SE3& ego_from_lidar) {
  const SE3 lidar_from_ego = ego_from_lidar.inverse();
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : t.points) {
    // The LiDAR origin at pose p (ego frame of the current key frame), then in the current LiDAR frame.
    const SE3 pose = SE2(p.x, p.y, p.yaw).toSE3();
    const Eigen::Vector3d origin = pose * ego_from_lidar.translation();
    out.push_back((lidar_from_ego * origin).head<2>());
  }
  return out;
}

namespace {

void checkConvention(const std::string& c) {
  if (c != "stp3" && c != "uniad" && c != "any") {
    throw std::invalid_argument("unknown metric convention '" + c + "' (known: stp3, uniad, any)");
  }
}

// Obstacle cells of a layer given in the ego frame, looked up at a point of the LiDAR frame.
bool occupiedAt(const std::vector<float>& layer, const BevGridSpec& g, const Eigen::Vector2d& ego_xy) {
  const auto c = g.cellOf(ego_xy);
  return c && layer[g.flatIndex(c->x(), c->y())] > 0.5f;
}

// The ST-P3 box: unrotated in the LiDAR frame, centred 0.5 m ahead (LiDAR +y) of the origin.
bool stp3BoxHits(const std::vector<float>& layer, const BevGridSpec& g, const Eigen::Vector2d& lidar_origin,
                 const SE3& ego_from_lidar, const EgoFootprint& fp, bool layer_in_lidar_frame) {
  // Cells of the metric grid are those of the LiDAR frame; walk the box's cells there and look the
  // obstacles up in the ego-frame layer.
  const Eigen::Vector2d centre = lidar_origin + Eigen::Vector2d(0.0, 0.5);
  const double hx = 0.5 * fp.width, hy = 0.5 * fp.length;  // x lateral, y forward
  const double res = g.resolution;
  for (double x = std::floor((centre.x() - hx) / res) * res + 0.5 * res; x <= centre.x() + hx; x += res) {
    if (x < centre.x() - hx) continue;
    for (double y = std::floor((centre.y() - hy) / res) * res + 0.5 * res; y <= centre.y() + hy; y += res) {
      if (y < centre.y() - hy) continue;
      if (layer_in_lidar_frame) {
        if (occupiedAt(layer, g, {x, y})) return true;
        continue;
      }
      const Eigen::Vector3d ego = ego_from_lidar * Eigen::Vector3d(x, y, 0.0);
      if (occupiedAt(layer, g, ego.head<2>())) return true;
    }
  }
  return false;
}

bool rotatedBoxHits(const LayerPrefixSum& layer, const TrajectoryPoint& p, const EgoFootprint& fp) {
  return layer.sum(footprintRect(fp, p.x, p.y, p.yaw)) > 0.5f;
}

}  // namespace

StepMetrics stepMetrics(const OpenLoopMetricInput& in, const std::string& convention, const EgoFootprint& fp) {
  checkConvention(convention);
  const std::size_t n = in.plan.size();
  if (in.gt.size() != n) throw std::invalid_argument("open-loop metrics: plan and GT have different lengths");
  if (in.obstacles.size() < n) throw std::invalid_argument("open-loop metrics: one obstacle layer per step needed");
  StepMetrics m;
  const bool lidar_frame = convention != "any";
  const auto plan_track = lidar_frame ? lidarOriginTrack(in.plan, in.ego_from_lidar) : std::vector<Eigen::Vector2d>{};
  const auto gt_track = lidar_frame ? lidarOriginTrack(in.gt, in.ego_from_lidar) : std::vector<Eigen::Vector2d>{};
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d a = lidar_frame ? plan_track[k] : in.plan.xy(k);
    const Eigen::Vector2d b = lidar_frame ? gt_track[k] : in.gt.xy(k);
    m.l2.push_back((a - b).norm());
    bool hit, gt_hit;
    if (lidar_frame) {
      const bool own = in.obstacles_lidar.size() >= n;
      const auto& layer = own ? in.obstacles_lidar[k] : in.obstacles[k];
      hit = stp3BoxHits(layer, in.grid, plan_track[k], in.ego_from_lidar, fp, own);
      gt_hit = stp3BoxHits(layer, in.grid, gt_track[k], in.ego_from_lidar, fp, own);
    } else {
      const LayerPrefixSum layer(in.obstacles[k].data(), in.grid);  // once per step, for plan and GT
      hit = rotatedBoxHits(layer, in.plan.points[k], fp);
      gt_hit = rotatedBoxHits(layer, in.gt.points[k], fp);
    }
    m.gt_collides.push_back(gt_hit);
    m.collision.push_back(hit && !gt_hit);
  }
  return m;
}

double l2At(const StepMetrics& m, double horizon_s, const std::string& convention, double dt) {
  checkConvention(convention);
  const int steps = static_cast<int>(std::lround(horizon_s / dt));
  if (steps < 1 || steps > static_cast<int>(m.l2.size())) throw std::invalid_argument("l2At: horizon beyond the plan");
  if (convention == "uniad") return m.l2[steps - 1];
  double s = 0;
  for (int k = 0; k < steps; ++k) s += m.l2[k];
  return s / steps;  // stp3 and any average the steps
}

double collisionAt(const StepMetrics& m, double horizon_s, const std::string& convention, double dt) {
  checkConvention(convention);
  const int steps = static_cast<int>(std::lround(horizon_s / dt));
  if (steps < 1 || steps > static_cast<int>(m.collision.size())) {
    throw std::invalid_argument("collisionAt: horizon beyond the plan");
  }
  if (convention == "uniad") return m.collision[steps - 1] ? 1.0 : 0.0;
  if (convention == "any") {
    for (int k = 0; k < steps; ++k) {
      if (m.collision[k]) return 1.0;
    }
    return 0.0;
  }
  double s = 0;
  for (int k = 0; k < steps; ++k) s += m.collision[k] ? 1.0 : 0.0;
  return s / steps;
}

}  // namespace occloop
