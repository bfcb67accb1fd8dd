#include "planning/costs/cost_context.hpp"

#include "core/math/fast_trig.hpp"

#include <algorithm>
#include <cmath>

namespace occloop {

CostContext::CostContext(const PlanningInput& input, const EgoFootprint& footprint)
    : input_(input), footprint_(footprint), obstacle_(input.bev.steps), headway_(input.bev.steps) {}

int CostContext::layerOf(int pose, double traj_dt) const {
  const int layer = static_cast<int>(std::lround((pose + 1) * traj_dt / input_.bev.dt));
  return std::clamp(layer, 0, input_.bev.steps - 1);
}

const LayerPrefixSum& CostContext::obstacle(int pose, double traj_dt) {
  const int k = layerOf(pose, traj_dt);
  if (!obstacle_[k]) obstacle_[k].emplace(input_.bev.obstacleLayer(k), grid());
  return *obstacle_[k];
}

const LayerPrefixSum& CostContext::obstacleOnDrivable(int pose, double traj_dt) {
  const int k = layerOf(pose, traj_dt);
  if (!headway_[k]) {
    std::vector<float> product(static_cast<std::size_t>(input_.bev.cells()));
    const float* occ = input_.bev.obstacleLayer(k);
    for (std::size_t i = 0; i < product.size(); ++i) product[i] = occ[i] * input_.bev.drivable[i];
    headway_[k].emplace(product.data(), grid());
  }
  return *headway_[k];
}

const LayerPrefixSum& CostContext::nonDrivable() {
  if (!non_drivable_) {
    std::vector<float> inv(input_.bev.drivable.size());
    for (std::size_t i = 0; i < inv.size(); ++i) inv[i] = 1.f - std::clamp(input_.bev.drivable[i], 0.f, 1.f);
    non_drivable_.emplace(inv.data(), grid());
  }
  return *non_drivable_;
}

const LayerPrefixSum& CostContext::laneDividerCost(double radius_m) {
  if (!lane_ || lane_radius_ != radius_m) {
    const BevGridSpec& g = grid();
    std::vector<float> cost(static_cast<std::size_t>(g.numCells()), 0.f);
    const int r = static_cast<int>(std::ceil(radius_m / g.resolution));
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) {
        if (input_.bev.lane_divider[g.flatIndex(i, j)] < 0.5f) continue;
        for (int dj = -r; dj <= r; ++dj) {
          for (int di = -r; di <= r; ++di) {
            const int ii = i + di, jj = j + dj;
            if (ii < 0 || jj < 0 || ii >= g.nx || jj >= g.ny) continue;
            const double d = g.resolution * std::sqrt(double(di * di + dj * dj));
            if (d > radius_m) continue;
            float& c = cost[g.flatIndex(ii, jj)];
            c = std::max(c, static_cast<float>((1.0 - d / radius_m) * (1.0 - d / radius_m)));
          }
        }
      }
    }
    lane_.emplace(cost.data(), g);
    lane_radius_ = radius_m;
  }
  return *lane_;
}

const CostContext::PoseGeometry& CostContext::geometry(const CandidateSet& c) {
  if (geometry_for_ == &c && geometry_size_ == c.x.size()) return geometry_;
  const std::size_t n = c.x.size();
  geometry_.cos_yaw.resize(n);
  geometry_.sin_yaw.resize(n);
  geometry_.span_begin.resize(n + 1);
  // A footprint covers at most ceil(diagonal / resolution) + 1 rows.
  const BevGridSpec& g = grid();
  const int max_rows =
      static_cast<int>(std::ceil(std::hypot(footprint_.length, footprint_.width) / g.resolution)) + 2;
  geometry_.spans.resize(n * max_rows);
  RowSpan* out = geometry_.spans.data();
  std::int32_t used = 0;
  for (std::size_t q = 0; q < n; ++q) {
    double sn, cs;
    fastSinCos(c.yaw[q], sn, cs);
    geometry_.cos_yaw[q] = static_cast<float>(cs);
    geometry_.sin_yaw[q] = static_cast<float>(sn);
    geometry_.span_begin[q] = used;
    forEachRectRow(g, footprintRect(footprint_, c.x[q], c.y[q], cs, sn, 0.0, 0.0), [&](int j, int i0, int i1) {
      out[used++] = {static_cast<std::int16_t>(j), static_cast<std::int16_t>(i0), static_cast<std::int16_t>(i1)};
    });
  }
  geometry_.span_begin[n] = used;
  geometry_for_ = &c;
  geometry_size_ = n;
  return geometry_;
}

}  // namespace occloop
