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

// The counts of non-zero cells say where a rectangle can hold one: where they say none, its
// centres hold only zeros (brute force over every cell); a rectangle over a non-zero cell's centre
// is always near one; an empty layer has none anywhere.
TEST(Footprint, NonzeroCountsFindEveryRectangleThatHoldsANonZeroCell) {
  const BevGridSpec g = BevGridSpec::stp3();
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> val(0.f, 1.f);
  std::vector<float> layer(g.numCells(), 0.f);
  for (auto& v : layer) v = val(rng) < 0.002f ? 0.5f + val(rng) : 0.f;  // ~80 sparse cells
  NonzeroCounts counts;
  counts.build(layer.data(), g);
  std::uniform_real_distribution<double> pos(-52, 52), ang(-M_PI, M_PI), size(0.2, 20);
  int skipped = 0, kept = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double yaw = ang(rng);
    const OrientedRect r{pos(rng), pos(rng), std::cos(yaw), std::sin(yaw), size(rng), 0.2 + 0.1 * size(rng)};
    bool holds = false;
    for (int j = 0; j < g.ny && !holds; ++j) {
      for (int i = 0; i < g.nx && !holds; ++i) {
        const Eigen::Vector2d c = g.centerOf(i, j);
        const double dx = c.x() - r.cx, dy = c.y() - r.cy;
        const double u = r.cos_yaw * dx + r.sin_yaw * dy, w = -r.sin_yaw * dx + r.cos_yaw * dy;
        holds = std::abs(u) <= r.half_length && std::abs(w) <= r.half_width && layer[g.flatIndex(i, j)] != 0.f;
      }
    }
    const bool near = counts.anyNear(r);
    if (holds) {
      EXPECT_TRUE(near) << trial;
    }
    (near ? kept : skipped)++;
  }
  EXPECT_GT(skipped, 500);  // the test has teeth: most rectangles over a sparse layer are skipped
  EXPECT_GT(kept, 100);
  const std::vector<float> empty(g.numCells(), 0.f);
  counts.build(empty.data(), g);
  EXPECT_FALSE(counts.anyNear({0, 0, 1, 0, 60, 60}));
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

struct RandomPoses {
  std::vector<float> x, y, c, s;
  PoseBatch batch() const { return {x.data(), y.data(), c.data(), s.data(), static_cast<int>(x.size())}; }
};

// Random poses over the grid and beyond its edge, a quarter of them on the axes (the batch path's
// special case) and some a hair off them.
RandomPoses randomPoses(int n, std::mt19937& rng) {
  std::uniform_real_distribution<float> pos(-55, 55), ang(-3.14159f, 3.14159f), u(0, 1);
  RandomPoses p;
  for (int i = 0; i < n; ++i) {
    float yaw = ang(rng);
    if (u(rng) < 0.25f) yaw = static_cast<float>(M_PI / 2) * static_cast<float>(i % 4 - 1);
    if (u(rng) < 0.05f) yaw += 1e-7f;
    p.x.push_back(pos(rng));
    p.y.push_back(pos(rng));
    p.c.push_back(static_cast<float>(std::cos(yaw)));
    p.s.push_back(static_cast<float>(std::sin(yaw)));
    if (i % 4 == 1) p.c.back() = 0.f, p.s.back() = 1.f;  // exactly vertical
    if (i % 4 == 3) p.c.back() = 1.f, p.s.back() = 0.f;  // exactly horizontal
  }
  return p;
}

// Brute force over cell centres with the rectangle grown by `margin` (negative shrinks it).
double bruteSum(const BevGridSpec& g, const std::vector<float>& layer, double cx, double cy, double c, double s,
                double hl, double hw, double margin) {
  double total = 0;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const Eigen::Vector2d p = g.centerOf(i, j);
      const double dx = p.x() - cx, dy = p.y() - cy;
      if (std::abs(c * dx + s * dy) <= hl + margin && std::abs(-s * dx + c * dy) <= hw + margin) {
        total += layer[g.flatIndex(i, j)];
      }
    }
  }
  return total;
}

// Prefix tables: the vectorised and the portable build agree bit for bit, on fractional values and
// products too, and both sum a row to within float rounding of the exact sum.
TEST(Footprint, PrefixBuildsAgreeOnBothPaths) {
  const BevGridSpec g = BevGridSpec::stp3();
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> val(0.f, 1.f);
  std::vector<float> a(g.numCells()), b(g.numCells());
  for (auto& v : a) v = val(rng);
  for (auto& v : b) v = val(rng) < 0.5f ? 1.f : val(rng);
  LayerPrefixSum fast, portable;
  fast.buildProduct(a.data(), b.data(), g);
  portable.buildPortable(a.data(), b.data(), g);
  const OrientedRect whole_row{0.0, g.min_y + 0.25, 1.0, 0.0, 50.0, 0.1};  // the first row, all columns
  double exact = 0;
  for (int i = 0; i < g.nx; ++i) exact += double(a[i]) * b[i];
  EXPECT_NEAR(fast.sum(whole_row), exact, 1e-3);
  std::mt19937 prng(8);
  const RandomPoses poses = randomPoses(64, prng);
  std::vector<float> x(64), y(64);
  fast.sumBatch(poses.batch(), footprintShape(EgoFootprint{}, 1.0), x.data());
  float* outs[1] = {y.data()};
  portable.sumBatchScalar(poses.batch(), footprintShape(EgoFootprint{}, 1.0), outs);
  EXPECT_EQ(x, y);
  for (int j = 0; j < g.ny; j += 37) {
    for (int i = 0; i < g.nx; i += 13) {
      const OrientedRect cell{g.min_x + (i + 0.5) * g.resolution, g.min_y + (j + 0.5) * g.resolution, 1, 0, 0.1, 0.1};
      ASSERT_EQ(fast.sum(cell), portable.sum(cell)) << i << ", " << j;
    }
  }
}

// The batch path (single precision) classifies every cell centre farther than 1e-5 m from the edge
// as the exact rule does, whatever the heading; the vectorised and the portable path agree bit for
// bit; two interleaved channels give what two single layers give.
TEST(Footprint, BatchesAreExactAwayFromTheEdgeAndTheSameOnBothPaths) {
  const BevGridSpec g = BevGridSpec::stp3();
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> val(0.f, 1.f);
  std::vector<float> a(g.numCells()), b(g.numCells());
  for (auto& v : a) v = val(rng) < 0.4f ? val(rng) : 0.f;
  for (auto& v : b) v = val(rng) < 0.2f ? 1.f : 0.f;
  const LayerPrefixSum pa(a.data(), g), pb(b.data(), g), pab(a.data(), b.data(), g);
  ASSERT_EQ(pab.channels(), 2);
  const RandomPoses poses = randomPoses(203, rng);  // not a multiple of 8: the tail takes the portable path
  const PoseBatch batch = poses.batch();
  const std::vector<RectShape> shapes = {footprintShape(EgoFootprint{}), footprintShape(EgoFootprint{}, 1.0),
                                         footprintShape(EgoFootprint{}, 0.0, 10.0), {0.2, 0.2, 0.0}, {7.0, 0.3, -2.0}};
  const std::size_t n = poses.x.size();
  for (const RectShape& shape : shapes) {
    std::vector<float> fast(n), portable(n), ch0(n), ch1(n), single_b(n);
    pa.sumBatch(batch, shape, fast.data());
    float* portable_out[1] = {portable.data()};
    pa.sumBatchScalar(batch, shape, portable_out);
    float* two[2] = {ch0.data(), ch1.data()};
    pab.sumBatch(batch, shape, two);
    pb.sumBatch(batch, shape, single_b.data());
    for (std::size_t q = 0; q < n; ++q) {
      ASSERT_EQ(fast[q], portable[q]) << "pose " << q;
      ASSERT_EQ(ch0[q], fast[q]) << "pose " << q;
      ASSERT_EQ(ch1[q], single_b[q]) << "pose " << q;
      const double c = poses.c[q], s = poses.s[q];
      const double cx = poses.x[q] + c * shape.along, cy = poses.y[q] + s * shape.along;
      const double inner = bruteSum(g, a, cx, cy, c, s, shape.half_length, shape.half_width, -1e-5);
      const double outer = bruteSum(g, a, cx, cy, c, s, shape.half_length, shape.half_width, 1e-5);
      EXPECT_GE(fast[q], inner - 1e-3) << "pose " << q;
      EXPECT_LE(fast[q], outer + 1e-3) << "pose " << q;
    }
  }
}

}  // namespace
}  // namespace occloop
