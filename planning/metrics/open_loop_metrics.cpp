#include "planning/metrics/open_loop_metrics.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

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

const std::vector<std::string>& metricConventions() {
  static const std::vector<std::string> names = {"stp3", "stp3_exact", "uniad", "any"};
  return names;
}

namespace {

// ST-P3's metric box is centred this far ahead (LiDAR +y) of the LiDAR origin.
constexpr double kStp3BoxAheadOfLidar = 0.5;
constexpr double kPolygonVertexEpsilon = 1e-12;  // skimage's tolerance for a point on a vertex

void checkConvention(const std::string& c) {
  const auto& names = metricConventions();
  if (std::find(names.begin(), names.end(), c) == names.end()) {
    throw std::invalid_argument(fmt::format("unknown metric convention '{}' (known: {})", c, fmt::join(names, ", ")));
  }
}

// Obstacle cells of a layer given in the ego frame, looked up at a point of the LiDAR frame.
bool occupiedAt(const std::vector<float>& layer, const BevGridSpec& g, const Eigen::Vector2d& ego_xy) {
  const auto c = g.cellOf(ego_xy);
  return c && layer[g.flatIndex(c->x(), c->y())] > 0.5f;
}

// A layer and how a LiDAR-frame point is looked up in it.
struct MetricLayer {
  const std::vector<float>& cells;
  const BevGridSpec& grid;
  const SE3& ego_from_lidar;
  bool in_lidar_frame;
  bool occupied(const Eigen::Vector2d& lidar_xy) const {
    if (in_lidar_frame) return occupiedAt(cells, grid, lidar_xy);
    return occupiedAt(cells, grid, (ego_from_lidar * Eigen::Vector3d(lidar_xy.x(), lidar_xy.y(), 0.0)).head<2>());
  }
};

// The exact box: unrotated in the LiDAR frame, centred 0.5 m ahead (LiDAR +y) of the origin; every
// cell of the metric grid whose centre lies in it.
bool exactBoxHits(const MetricLayer& layer, const Eigen::Vector2d& lidar_origin, const EgoFootprint& fp) {
  const Eigen::Vector2d centre = lidar_origin + Eigen::Vector2d(0.0, kStp3BoxAheadOfLidar);
  const double hx = 0.5 * fp.width, hy = 0.5 * fp.length;  // x lateral, y forward
  const double res = layer.grid.resolution;
  for (double x = std::floor((centre.x() - hx) / res) * res + 0.5 * res; x <= centre.x() + hx; x += res) {
    if (x < centre.x() - hx) continue;
    for (double y = std::floor((centre.y() - hy) / res) * res + 0.5 * res; y <= centre.y() + hy; y += res) {
      if (y < centre.y() - hy) continue;
      if (layer.occupied({x, y})) return true;
    }
  }
  return false;
}

// numpy's astype(np.int32) of a float: truncation towards zero (NaN and overflow to INT32_MIN, as
// on x86).
int truncToInt32(double v) {
  if (!(v > -2147483649.0 && v < 2147483648.0)) return std::numeric_limits<int>::min();
  return static_cast<int>(v);
}

// ST-P3's grid: rows forward (LiDAR y), columns lateral (lateral_sign * LiDAR x), the first cell's
// centre at bx, cells dx apart.
struct Stp3Grid {
  const BevGridSpec& g;
  double lateral_sign;  // -1: ST-P3 (columns along -x), +1: UniAD
  double bxForward() const { return g.min_y + 0.5 * g.resolution; }
  double bxLateral() const { return g.min_x + 0.5 * g.resolution; }
  // The LiDAR-frame centre of cell (row, col).
  Eigen::Vector2d centre(int row, int col) const {
    return {lateral_sign * (bxLateral() + col * g.resolution), bxForward() + row * g.resolution};
  }
};

// evaluate_single_coll for one pose: the pattern shifted by the pose's offset / dx, truncated and
// clipped to the grid.
bool gridRuleHits(const MetricLayer& layer, const Stp3Grid& sg, const std::vector<Eigen::Vector2i>& pattern,
                  const Eigen::Vector2d& lidar_origin) {
  const double dx = sg.g.resolution;
  const double forward = lidar_origin.y() / dx, lateral = sg.lateral_sign * lidar_origin.x() / dx;
  for (const Eigen::Vector2i& rc : pattern) {
    const int row = std::clamp(truncToInt32(forward + rc.x()), 0, sg.g.ny - 1);
    const int col = std::clamp(truncToInt32(lateral + rc.y()), 0, sg.g.nx - 1);
    if (layer.occupied(sg.centre(row, col))) return true;
  }
  return false;
}

// evaluate_coll's point metric: the pose's own cell, (p - bx) / dx truncated; off the grid, no hit.
bool gridRulePointHits(const MetricLayer& layer, const Stp3Grid& sg, const Eigen::Vector2d& lidar_origin) {
  const double dx = sg.g.resolution;
  const int row = truncToInt32((lidar_origin.y() - sg.bxForward()) / dx);
  const int col = truncToInt32((sg.lateral_sign * lidar_origin.x() - sg.bxLateral()) / dx);
  if (row < 0 || row >= sg.g.ny || col < 0 || col >= sg.g.nx) return false;
  return layer.occupied(sg.centre(row, col));
}

bool rotatedBoxHits(const LayerPrefixSum& layer, const TrajectoryPoint& p, const EgoFootprint& fp) {
  return layer.sum(footprintRect(fp, p.x, p.y, p.yaw)) > 0.5f;
}

// skimage's point_in_polygon: 0 outside, 1 inside, 2 on a vertex, 3 on an edge.
int pointInPolygon(const std::vector<double>& xp, const std::vector<double>& yp, double x, double y) {
  const std::size_t n = xp.size();
  int left = 0, right = 0;
  double x1 = xp[n - 1] - x, y1 = yp[n - 1] - y;
  for (std::size_t i = 0; i < n; ++i) {
    const double x0 = xp[i] - x, y0 = yp[i] - y;
    if (std::abs(x0) < kPolygonVertexEpsilon && std::abs(y0) < kPolygonVertexEpsilon) return 2;
    if ((y0 > 0) != (y1 > 0) && (x0 * y1 - x1 * y0) / (y1 - y0) > 0) ++right;
    if ((y0 < 0) != (y1 < 0) && (x0 * y1 - x1 * y0) / (y1 - y0) < 0) ++left;
    x1 = x0;
    y1 = y0;
  }
  if ((right & 1) != (left & 1)) return 3;
  return (right & 1) ? 1 : 0;
}

}  // namespace

std::vector<Eigen::Vector2i> polygonCells(const std::vector<double>& rows, const std::vector<double>& cols) {
  if (rows.size() != cols.size() || rows.empty()) throw std::invalid_argument("polygonCells: rows and cols differ or are empty");
  const auto [r_lo, r_hi] = std::minmax_element(rows.begin(), rows.end());
  const auto [c_lo, c_hi] = std::minmax_element(cols.begin(), cols.end());
  const int min_r = static_cast<int>(std::max(0.0, *r_lo)), max_r = static_cast<int>(std::ceil(*r_hi));
  const int min_c = static_cast<int>(std::max(0.0, *c_lo)), max_c = static_cast<int>(std::ceil(*c_hi));
  std::vector<Eigen::Vector2i> cells;
  for (int r = min_r; r <= max_r; ++r) {
    for (int c = min_c; c <= max_c; ++c) {
      if (pointInPolygon(cols, rows, c, r) != 0) cells.emplace_back(r, c);
    }
  }
  return cells;
}

std::vector<Eigen::Vector2i> stp3FootprintPattern(const EgoFootprint& fp, const BevGridSpec& g) {
  const Stp3Grid sg{g, -1.0};
  const double back = -0.5 * fp.length + kStp3BoxAheadOfLidar, front = 0.5 * fp.length + kStp3BoxAheadOfLidar;
  const double half_w = 0.5 * fp.width;
  std::vector<double> rows, cols;
  for (const auto& [f, l] : {std::pair{back, half_w}, {front, half_w}, {front, -half_w}, {back, -half_w}}) {
    rows.push_back((f - sg.bxForward()) / g.resolution);
    cols.push_back((l - sg.bxLateral()) / g.resolution);
  }
  return polygonCells(rows, cols);
}

StepMetrics stepMetrics(const OpenLoopMetricInput& in, const std::string& convention, const EgoFootprint& fp) {
  checkConvention(convention);
  const std::size_t n = in.plan.size();
  if (in.gt.size() != n) throw std::invalid_argument("open-loop metrics: plan and GT have different lengths");
  if (in.obstacles.size() < n) throw std::invalid_argument("open-loop metrics: one obstacle layer per step needed");
  StepMetrics m;
  if (convention == "any") {
    for (std::size_t k = 0; k < n; ++k) {
      m.l2.push_back((in.plan.xy(k) - in.gt.xy(k)).norm());
      const LayerPrefixSum layer(in.obstacles[k].data(), in.grid);  // once per step, for plan and GT
      const bool gt_hit = rotatedBoxHits(layer, in.gt.points[k], fp);
      m.gt_collides.push_back(gt_hit);
      m.collision.push_back(rotatedBoxHits(layer, in.plan.points[k], fp) && !gt_hit);
    }
    return m;
  }
  const auto plan_track = lidarOriginTrack(in.plan, in.ego_from_lidar);
  const auto gt_track = lidarOriginTrack(in.gt, in.ego_from_lidar);
  const bool grid_rule = convention != "stp3_exact";
  const Stp3Grid sg{in.grid, convention == "uniad" ? 1.0 : -1.0};
  const std::vector<Eigen::Vector2i> pattern = grid_rule ? stp3FootprintPattern(fp, in.grid) : std::vector<Eigen::Vector2i>{};
  const bool own = in.obstacles_lidar.size() >= n;
  for (std::size_t k = 0; k < n; ++k) {
    m.l2.push_back((plan_track[k] - gt_track[k]).norm());
    const MetricLayer layer{own ? in.obstacles_lidar[k] : in.obstacles[k], in.grid, in.ego_from_lidar, own};
    const auto hits = [&](const Eigen::Vector2d& p) { return grid_rule ? gridRuleHits(layer, sg, pattern, p) : exactBoxHits(layer, p, fp); };
    const bool gt_hit = hits(gt_track[k]);
    m.gt_collides.push_back(gt_hit);
    m.collision.push_back(hits(plan_track[k]) && !gt_hit);
    if (grid_rule) m.point_collision.push_back(gridRulePointHits(layer, sg, plan_track[k]) && !gt_hit);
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
