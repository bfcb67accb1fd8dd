#include "core/math/cell_index.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace occloop {
namespace {

int divided(double v, double origin, double resolution) { return static_cast<int>(std::floor((v - origin) / resolution)); }

// The same cell as the division for random coordinates, for coordinates on and a few ulps beside
// every cell edge (where the product and the quotient can round apart), and far out.
TEST(CellIndexer, GivesTheCellOfTheDivisionEverywhere) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> coord(-3000.0, 3000.0);
  for (const double resolution : {0.2, 0.25, 0.1, 0.4, 1.0 / 3.0, 0.5}) {
    for (const double origin : {-1234.56, 0.0, -40.0, 17.3}) {
      const CellIndexer cell(origin, resolution);
      for (int k = 0; k < 20000; ++k) {
        const double v = coord(rng);
        ASSERT_EQ(cell(v), divided(v, origin, resolution)) << v;
      }
      for (int i = -2000; i <= 2000; ++i) {
        double v = origin + i * resolution;
        for (int step = 0; step < 4; ++step) v = std::nextafter(v, -INFINITY);
        for (int step = 0; step < 9; ++step, v = std::nextafter(v, INFINITY)) {
          ASSERT_EQ(cell(v), divided(v, origin, resolution)) << "edge " << i << " at " << v;
        }
      }
    }
  }
  const CellIndexer cell(-10.0, 0.2);
  EXPECT_EQ(cell(-10.0), 0);
  EXPECT_EQ(cell(-10.1), -1);
  EXPECT_EQ(cell(1e8), divided(1e8, -10.0, 0.2));  // 5e8 cells: the product
  EXPECT_EQ(cell(3e8), divided(3e8, -10.0, 0.2));  // 1.5e9 cells: the division itself
  EXPECT_EQ(cell(1e12), std::numeric_limits<int>::min());  // past int's range: outside every raster
  EXPECT_EQ(cell(-1e12), std::numeric_limits<int>::min());
  EXPECT_EQ(cell(std::nan("")), std::numeric_limits<int>::min());
}

}  // namespace
}  // namespace occloop
