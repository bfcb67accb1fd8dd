#include "planning/costs/normalization.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace occloop {
namespace {

class NoNormalization : public Normalization {
 public:
  std::string name() const override { return "none"; }
  void apply(CostContext&, const CandidateSet&, std::vector<float>&) const override {}
};

class MaxNormalization : public Normalization {
 public:
  std::string name() const override { return "max"; }
  void apply(CostContext&, const CandidateSet&, std::vector<float>& v) const override {
    if (v.empty()) return;
    const float m = *std::max_element(v.begin(), v.end());
    if (m > 0.f) {
      for (float& x : v) x /= m;
    }
  }
};

class DensityNormalization : public Normalization {
 public:
  std::string name() const override { return "density"; }
  void apply(CostContext& ctx, const CandidateSet& c, std::vector<float>& v) const override {
    const double d = reachableOccupiedFraction(ctx, c);
    if (d > 0) {
      for (float& x : v) x = static_cast<float>(x / d);
    }
  }
};

class RankNormalization : public Normalization {
 public:
  std::string name() const override { return "rank"; }
  void apply(CostContext&, const CandidateSet&, std::vector<float>& v) const override {
    const int n = static_cast<int>(v.size());
    if (n < 2) {
      std::fill(v.begin(), v.end(), 0.f);
      return;
    }
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return v[a] < v[b]; });
    std::vector<float> out(n);
    for (int s = 0; s < n;) {
      int e = s;
      while (e + 1 < n && v[order[e + 1]] == v[order[s]]) ++e;
      const float mean_rank = 0.5f * static_cast<float>(s + e) / static_cast<float>(n - 1);
      for (int k = s; k <= e; ++k) out[order[k]] = mean_rank;
      s = e + 1;
    }
    v = std::move(out);
  }
};

}  // namespace

double reachableOccupiedFraction(CostContext& ctx, const CandidateSet& c) {
  if (c.size() == 0) return 0.0;
  const auto [xmin, xmax] = std::minmax_element(c.x.begin(), c.x.end());
  const auto [ymin, ymax] = std::minmax_element(c.y.begin(), c.y.end());
  const EgoFootprint& fp = ctx.footprint();
  const double grow = std::hypot(0.5 * fp.length + fp.center_ahead_of_rear_axle, 0.5 * fp.width);
  const BevGridSpec& g = ctx.grid();
  const int i0 = std::max(0, static_cast<int>(std::floor((std::min(0.f, *xmin) - grow - g.min_x) / g.resolution)));
  const int i1 = std::min(g.nx - 1, static_cast<int>(std::floor((std::max(0.f, *xmax) + grow - g.min_x) / g.resolution)));
  const int j0 = std::max(0, static_cast<int>(std::floor((std::min(0.f, *ymin) - grow - g.min_y) / g.resolution)));
  const int j1 = std::min(g.ny - 1, static_cast<int>(std::floor((std::max(0.f, *ymax) + grow - g.min_y) / g.resolution)));
  if (i1 < i0 || j1 < j0) return 0.0;
  const float* occ = ctx.input().bev.obstacleLayer(ctx.layerOf(0, c.dt));
  double sum = 0;
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) sum += occ[g.flatIndex(i, j)];
  }
  return sum / (double(i1 - i0 + 1) * double(j1 - j0 + 1));
}

Registry<NormalizationFactory>& normalizationRegistry() {
  static Registry<NormalizationFactory> registry("normalization");
  return registry;
}

void registerBuiltinNormalizations() {
  auto& r = normalizationRegistry();
  r.add("none", [] { return std::make_unique<NoNormalization>(); });
  r.add("max", [] { return std::make_unique<MaxNormalization>(); });
  r.add("density", [] { return std::make_unique<DensityNormalization>(); });
  r.add("rank", [] { return std::make_unique<RankNormalization>(); });
}

std::unique_ptr<Normalization> makeNormalization(const std::string& name) {
  registerBuiltinNormalizations();
  return normalizationRegistry().get(name)();
}

std::vector<std::string> normalizationNames() {
  registerBuiltinNormalizations();
  return normalizationRegistry().names();
}

}  // namespace occloop
