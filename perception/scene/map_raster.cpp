#include "perception/scene/map_raster.hpp"

#include <algorithm>
#include <cmath>

namespace occloop {

void fillPolygon(std::vector<float>& layer, const BevGridSpec& g, const std::vector<Eigen::Vector2d>& ring,
                 float value) {
  if (ring.size() < 3) return;
  double lo_y = ring[0].y(), hi_y = ring[0].y();
  for (const auto& p : ring) {
    lo_y = std::min(lo_y, p.y());
    hi_y = std::max(hi_y, p.y());
  }
  const int j0 = std::max(0, static_cast<int>(std::ceil((lo_y - g.min_y) / g.resolution - 0.5)));
  const int j1 = std::min(g.ny - 1, static_cast<int>(std::floor((hi_y - g.min_y) / g.resolution - 0.5)));
  std::vector<double> xs;
  for (int j = j0; j <= j1; ++j) {
    const double y = g.min_y + (j + 0.5) * g.resolution;
    xs.clear();
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const Eigen::Vector2d& a = ring[k];
      const Eigen::Vector2d& b = ring[(k + 1) % ring.size()];
      if ((a.y() <= y) == (b.y() <= y)) continue;  // the edge does not cross this row's centre line
      xs.push_back(a.x() + (y - a.y()) / (b.y() - a.y()) * (b.x() - a.x()));
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const int i0 = std::max(0, static_cast<int>(std::ceil((xs[k] - g.min_x) / g.resolution - 0.5)));
      const int i1 = std::min(g.nx - 1, static_cast<int>(std::floor((xs[k + 1] - g.min_x) / g.resolution - 0.5)));
      for (int i = i0; i <= i1; ++i) layer[g.flatIndex(i, j)] = value;
    }
  }
}

void drawPolyline(std::vector<float>& layer, const BevGridSpec& g, const std::vector<Eigen::Vector2d>& points) {
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    const Eigen::Vector2d a = points[k], d = points[k + 1] - points[k];
    const int n = std::max(1, static_cast<int>(std::ceil(d.norm() / (0.25 * g.resolution))));
    for (int s = 0; s <= n; ++s) {
      if (const auto c = g.cellOf(a + d * (double(s) / n))) layer[g.flatIndex(c->x(), c->y())] = 1.f;
    }
  }
}

MapRaster rasterizeMap(const nuscenes::MapExpansion& map, const SE3& global_from_ego, const BevGridSpec& grid) {
  MapRaster out;
  out.grid = grid;
  out.drivable.assign(static_cast<std::size_t>(grid.numCells()), 0.f);
  out.lane_divider.assign(out.drivable.size(), 0.f);
  const SE3 ego_from_global = global_from_ego.inverse();
  // Geometry farther than the grid's half diagonal from the ego cannot touch it.
  const Eigen::Vector2d centre = global_from_ego.translation().head<2>();
  const double reach = 0.5 * std::hypot(grid.nx * grid.resolution, grid.ny * grid.resolution) +
                       std::hypot(grid.min_x + 0.5 * grid.nx * grid.resolution, grid.min_y + 0.5 * grid.ny * grid.resolution);
  const auto toEgo = [&](const std::vector<Eigen::Vector2d>& pts, std::vector<Eigen::Vector2d>& out_pts) {
    out_pts.clear();
    bool near = false;
    Eigen::Vector2d lo = pts.empty() ? centre : pts[0], hi = lo;
    for (const auto& p : pts) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    // Distance from the ego to the bounding box of the points.
    const Eigen::Vector2d d = (lo - centre).cwiseMax(centre - hi).cwiseMax(Eigen::Vector2d::Zero());
    near = d.norm() <= reach;
    if (!near) return false;
    for (const auto& p : pts) out_pts.push_back((ego_from_global * Eigen::Vector3d(p.x(), p.y(), 0.0)).head<2>());
    return true;
  };
  std::vector<Eigen::Vector2d> ring;
  if (map.layers.count("drivable_area")) {
    for (const nuscenes::MapPolygon* poly : map.polygonsOf("drivable_area")) {
      if (!toEgo(poly->exterior, ring)) continue;
      fillPolygon(out.drivable, grid, ring, 1.f);
      for (const auto& hole : poly->holes) {
        if (toEgo(hole, ring)) fillPolygon(out.drivable, grid, ring, 0.f);
      }
    }
  }
  for (const char* layer : {"lane_divider", "road_divider"}) {
    if (!map.layers.count(layer)) continue;
    for (const nuscenes::MapLine* line : map.linesOf(layer)) {
      if (toEgo(line->points, ring)) drawPolyline(out.lane_divider, grid, ring);
    }
  }
  return out;
}

}  // namespace occloop
