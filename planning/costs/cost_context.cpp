#include "planning/costs/cost_context.hpp"

#include "core/math/fast_trig.hpp"
#include "planning/costs/route_projector.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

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

const NonzeroCounts& CostContext::obstacleCounts() {
  if (!obstacle_counts_) {
    std::vector<const float*> layers;
    for (int k = 0; k < input_.bev.steps; ++k) layers.push_back(input_.bev.obstacleLayer(k));
    obstacle_counts_.emplace().build(layers, grid());
  }
  return *obstacle_counts_;
}

const LayerPrefixSum& CostContext::obstacleOnDrivable(int pose, double traj_dt) {
  const int k = layerOf(pose, traj_dt);
  if (!headway_[k]) {
    const float* occ = input_.bev.obstacleLayer(k);
    const float* drivable = input_.bev.drivable.data();
    headway_[k].emplace();
    headway_[k]->buildProduct(occ, drivable, grid());
  }
  return *headway_[k];
}

void CostContext::setLaneRadius(double radius_m) {
  if (!(radius_m > 0)) throw std::invalid_argument("lane divider radius must be positive");
  if (radius_m == lane_radius_) return;
  lane_radius_ = radius_m;
  static_layers_.reset();
  static_sums_valid_ = false;
}

namespace {

// (1 - d / r)^2 for cells within r of a divider cell (d in metres), else 0.
std::vector<float> laneDividerCostMap(const BevLayers& bev, double radius_m) {
  const BevGridSpec& g = bev.grid;
  std::vector<float> cost(static_cast<std::size_t>(g.numCells()), 0.f);
  const int r = static_cast<int>(std::ceil(radius_m / g.resolution));
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      if (bev.lane_divider[g.flatIndex(i, j)] < 0.5f) continue;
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
  return cost;
}

}  // namespace

const CostContext::StaticSums& CostContext::staticFootprintSums(const CandidateSet& c) {
  const PoseGeometry& geo = geometry(c);
  if (static_sums_valid_) return static_sums_;
  if (!static_layers_) {
    std::vector<float> non_drivable(input_.bev.drivable.size());
    for (std::size_t i = 0; i < non_drivable.size(); ++i) {
      non_drivable[i] = 1.f - std::clamp(input_.bev.drivable[i], 0.f, 1.f);
    }
    const std::vector<float> lane = laneDividerCostMap(input_.bev, lane_radius_);
    static_layers_.emplace(non_drivable.data(), lane.data(), grid());
  }
  static_sums_.non_drivable.resize(c.x.size());
  static_sums_.lane.resize(c.x.size());
  const RectShape plain = footprintShape(footprint_);
  for (int k = 0; k < geo.steps; ++k) {
    const std::size_t o = static_cast<std::size_t>(k) * geo.candidates;
    float* outs[2] = {static_sums_.non_drivable.data() + o, static_sums_.lane.data() + o};
    static_layers_->sumBatch(geo.step(k), plain, outs);
  }
  static_sums_valid_ = true;
  return static_sums_;
}

void CostContext::forgetCandidates() {
  geometry_for_ = nullptr;
  geometry_size_ = 0;
  static_sums_valid_ = false;
  route_for_ = nullptr;
  route_size_ = 0;
}

const CostContext::RouteProjection& CostContext::routeProjection(const CandidateSet& c) {
  if (route_for_ == &c && route_size_ == c.x.size()) return route_;
  route_for_ = &c;
  route_size_ = c.x.size();
  route_ = {};
  const RouteProjector route(input_.route_centreline);
  if (route.empty()) return route_;
  route_.lateral.resize(c.x.size());
  route_.heading_error.resize(c.x.size());
  route_.arc.resize(c.x.size());
  const int start = route.start();
  for (int i = 0; i < c.size(); ++i) {
    int segment = start;  // each candidate's poses searched on from its previous pose's segment
    for (int k = 0; k < c.steps; ++k) {
      const int q = c.index(i, k);
      route.project(c.x[q], c.y[q], c.yaw[q], segment, route_.lateral[q], route_.heading_error[q]);
      route_.arc[q] = route.arcLength(segment, c.x[q], c.y[q]);
    }
  }
  return route_;
}

const CostContext::PoseGeometry& CostContext::geometry(const CandidateSet& c) {
  if (geometry_for_ == &c && geometry_size_ == c.x.size()) return geometry_;
  static_sums_valid_ = false;
  const int n = c.size(), steps = c.steps;
  PoseGeometry& g = geometry_;
  g.candidates = n;
  g.steps = steps;
  for (auto* v : {&g.x, &g.y, &g.cos_yaw, &g.sin_yaw, &g.v}) v->resize(c.x.size());
  g.order.resize(c.x.size());
  // Counting sort of each step's poses by the footprint's half extent across rows.
  constexpr int kBuckets = 32;
  const double hl = 0.5 * footprint_.length, hw = 0.5 * footprint_.width;
  const double bucket_scale = (kBuckets - 1) / std::max(1e-6, std::hypot(hl, hw));
  std::vector<float> cs_all(c.x.size()), sn_all(c.x.size());
  std::vector<std::uint8_t> bucket(c.x.size());
  fastSinCosBatch(c.yaw.data(), sn_all.data(), cs_all.data(), static_cast<int>(c.yaw.size()));
  for (std::size_t q = 0; q < c.x.size(); ++q) {
    const double ext = std::abs(sn_all[q]) * hl + std::abs(cs_all[q]) * hw;
    bucket[q] = static_cast<std::uint8_t>(std::clamp(static_cast<int>(ext * bucket_scale), 0, kBuckets - 1));
  }
  for (int k = 0; k < steps; ++k) {
    std::array<int, kBuckets + 1> start{};
    for (int i = 0; i < n; ++i) ++start[bucket[c.index(i, k)] + 1];
    for (int b = 0; b < kBuckets; ++b) start[b + 1] += start[b];
    const std::size_t base = static_cast<std::size_t>(k) * n;
    for (int i = 0; i < n; ++i) {
      const int q = c.index(i, k);
      const std::size_t t = base + start[bucket[q]]++;
      g.order[t] = i;
      g.x[t] = c.x[q];
      g.y[t] = c.y[q];
      g.cos_yaw[t] = cs_all[q];
      g.sin_yaw[t] = sn_all[q];
      g.v[t] = c.v[q];
    }
  }
  geometry_for_ = &c;
  geometry_size_ = c.x.size();
  return geometry_;
}

}  // namespace occloop
