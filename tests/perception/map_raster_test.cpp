#include "perception/scene/map_raster.hpp"

#include <gtest/gtest.h>

namespace occloop {
namespace {

double total(const std::vector<float>& v) {
  double s = 0;
  for (float x : v) s += x;
  return s;
}

TEST(MapRaster, PolygonsFillCellCentresWithHolesAndLinesMarkTheirCells) {
  const BevGridSpec g = BevGridSpec::stp3();
  std::vector<float> layer(g.numCells(), 0.f);
  // A 10 m x 4 m rectangle: 20 x 8 cell centres; a 2 m x 2 m hole: 4 x 4.
  fillPolygon(layer, g, {{0, 0}, {10, 0}, {10, 4}, {0, 4}}, 1.f);
  EXPECT_EQ(total(layer), 160);
  fillPolygon(layer, g, {{2, 1}, {4, 1}, {4, 3}, {2, 3}}, 0.f);
  EXPECT_EQ(total(layer), 144);
  std::vector<float> lines(g.numCells(), 0.f);
  drawPolyline(lines, g, {{0.1, 0.1}, {9.9, 0.1}});  // along one row: 20 cells
  EXPECT_EQ(total(lines), 20);
}

TEST(MapRaster, MapGeometryIsDrawnInTheEgoFrame) {
  nuscenes::MapExpansion map;
  // Global: a road 8 m wide running north from (100, 200), a divider along its centre.
  map.polygons["p"] = {"p", {{96, 200}, {104, 200}, {104, 260}, {96, 260}}, {}};
  map.layers["drivable_area"].push_back({"d", {"p"}, "", {}, {}});
  map.lines["l"] = {"l", {{99.8, 200}, {99.8, 260}}};  // ego y = +0.2 (ego +y is global -x)
  map.layers["lane_divider"].push_back({"ld", {}, "l", {}, {}});
  // The ego stands at (100, 210) heading north (+y global): the road runs along its +x.
  SE3 global_from_ego(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())), {100, 210, 0});
  const MapRaster m = rasterizeMap(map, global_from_ego, BevGridSpec::stp3());
  const BevGridSpec& g = m.grid;
  auto at = [&](const std::vector<float>& l, double x, double y) { return l[g.flatIndex(g.cellOf({x, y})->x(), g.cellOf({x, y})->y())]; };
  EXPECT_EQ(at(m.drivable, 20, 0.3), 1.f);   // ahead, on the road
  EXPECT_EQ(at(m.drivable, 20, 5.0), 0.f);   // 5 m to the left: off the 4 m half width
  EXPECT_EQ(at(m.drivable, -12, 0.3), 0.f);  // behind the road's start (10 m back)
  EXPECT_EQ(at(m.lane_divider, 20, 0.2), 1.f);
  EXPECT_EQ(at(m.lane_divider, 20, 2.0), 0.f);
  // The road covers x in [-10, 50] and |y| <= 4 of the ego frame: 120 x 16 cells.
  EXPECT_EQ(total(m.drivable), 120 * 16);
}

}  // namespace
}  // namespace occloop
