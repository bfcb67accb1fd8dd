#include "planning/costs/footprint.hpp"

#include <algorithm>
#include <cmath>

namespace occloop {

OrientedRect footprintRect(const EgoFootprint& fp, double x, double y, double yaw, double margin, double ahead) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double along = fp.center_ahead_of_rear_axle + ahead;
  return {x + c * along, y + s * along, c, s, 0.5 * fp.length + margin, 0.5 * fp.width + margin};
}

void LayerPrefixSum::build(const float* layer, const BevGridSpec& grid) {
  grid_ = grid;
  const int nx = grid.nx, ny = grid.ny;
  prefix_.resize(static_cast<std::size_t>(ny) * (nx + 1));
  // Four rows at a time: four independent dependency chains keep the adder busy.
  int j = 0;
  const std::size_t stride = nx + 1;
  for (; j + 4 <= ny; j += 4) {
    float* p0 = prefix_.data() + j * stride;
    float* p1 = p0 + stride;
    float* p2 = p1 + stride;
    float* p3 = p2 + stride;
    const float* r0 = layer + static_cast<std::size_t>(j) * nx;
    const float* r1 = r0 + nx;
    const float* r2 = r1 + nx;
    const float* r3 = r2 + nx;
    float a0 = 0, a1 = 0, a2 = 0, a3 = 0;
    p0[0] = p1[0] = p2[0] = p3[0] = 0.f;
    for (int i = 0; i < nx; ++i) {
      p0[i + 1] = a0 += r0[i];
      p1[i + 1] = a1 += r1[i];
      p2[i + 1] = a2 += r2[i];
      p3[i + 1] = a3 += r3[i];
    }
  }
  for (; j < ny; ++j) {
    float* p = prefix_.data() + j * stride;
    const float* row = layer + static_cast<std::size_t>(j) * nx;
    p[0] = 0.f;
    for (int i = 0; i < nx; ++i) p[i + 1] = p[i] + row[i];
  }
}

float LayerPrefixSum::sum(const OrientedRect& r) const {
  float total = 0.f;
  const int stride = grid_.nx + 1;
  forEachRectRow(grid_, r, [&](int j, int i0, int i1) {
    const float* p = prefix_.data() + static_cast<std::size_t>(j) * stride;
    total += p[i1 + 1] - p[i0];
  });
  return total;
}

int LayerPrefixSum::count(const OrientedRect& r) const {
  int n = 0;
  forEachRectRow(grid_, r, [&](int, int i0, int i1) { n += i1 - i0 + 1; });
  return n;
}

}  // namespace occloop
