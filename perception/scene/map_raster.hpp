#pragma once
// The map expansion rasterized into the ego-frame BEV grid of one key frame: the drivable area
// (the `drivable_area` polygons, holes excluded) and the divider lines (`lane_divider` and
// `road_divider`). Both loops call it, so that every representation's planner sees the same map.

#include "core/formats/nuscenes/map_expansion.hpp"
#include "core/geometry/transform.hpp"
#include "core/grid/voxel_grid.hpp"
#include "perception/scene/scene_estimate.hpp"

namespace occloop {

MapRaster rasterizeMap(const nuscenes::MapExpansion& map, const SE3& global_from_ego, const BevGridSpec& grid);

// Cells whose centres lie inside the polygon (even-odd rule; a hole is a second ring) set to
// `value`. Vertices in the grid's frame.
void fillPolygon(std::vector<float>& layer, const BevGridSpec& grid, const std::vector<Eigen::Vector2d>& ring,
                 float value);
// Cells a polyline passes through set to 1 (sampled at a quarter cell).
void drawPolyline(std::vector<float>& layer, const BevGridSpec& grid, const std::vector<Eigen::Vector2d>& points);

}  // namespace occloop
