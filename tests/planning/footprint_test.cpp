#include "planning/costs/footprint.hpp"

#include <gtest/gtest.h>

#include <random>

namespace occloop {
namespace {

TEST(Footprint, EgoBoxFills32CellsOfTheStp3Grid) {
  const BevGridSpec g = BevGridSpec::stp3();
  std::vector<float> ones(g.numCells(), 1.f);
  const LayerPrefixSum p(ones.data(), g);
  const EgoFootprint fp;
  EXPECT_EQ(p.count(footprintRect(fp, 0, 0, 0)), 32);
  EXPECT_FLOAT_EQ(p.sum(footprintRect(fp, 0, 0, 0)), 32.f);
  // Grown by 1 m on every side: 12 x 8 cells.
  EXPECT_EQ(p.count(footprintRect(fp, 0, 0, 0, 1.0)), 96);
  // Off the grid: nothing.
  EXPECT_EQ(p.count(footprintRect(fp, 80, 0, 0)), 0);
}

// The scanline sum equals a brute-force sum over cell centres for rotated rectangles.
TEST(Footprint, PrefixSumsAreExactForRotatedRectangles) {
  const BevGridSpec g = BevGridSpec::stp3();
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> val(0.f, 1.f);
  std::vector<float> layer(g.numCells());
  for (auto& v : layer) v = val(rng) < 0.3f ? val(rng) : 0.f;
  const LayerPrefixSum p(layer.data(), g);
  std::uniform_real_distribution<double> pos(-45, 45), ang(-M_PI, M_PI), size(0.3, 6);
  for (int trial = 0; trial < 200; ++trial) {
    const OrientedRect r{pos(rng), pos(rng), 0, 0, size(rng), size(rng)};
    const double yaw = ang(rng);
    OrientedRect rr = r;
    rr.cos_yaw = std::cos(yaw);
    rr.sin_yaw = std::sin(yaw);
    double brute = 0;
    int n = 0;
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) {
        const Eigen::Vector2d c = g.centerOf(i, j);
        const double dx = c.x() - rr.cx, dy = c.y() - rr.cy;
        const double u = rr.cos_yaw * dx + rr.sin_yaw * dy, w = -rr.sin_yaw * dx + rr.cos_yaw * dy;
        if (std::abs(u) <= rr.half_length && std::abs(w) <= rr.half_width) {
          brute += layer[g.flatIndex(i, j)];
          ++n;
        }
      }
    }
    EXPECT_EQ(p.count(rr), n) << trial;
    EXPECT_NEAR(p.sum(rr), brute, 1e-3) << trial;
  }
}

}  // namespace
}  // namespace occloop
