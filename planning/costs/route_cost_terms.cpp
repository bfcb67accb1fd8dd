// The cost terms for driving a route (formulas in cost_terms.hpp): tracking the route's lane,
// staying off the lanes left of it, keeping to the previous plan, and ending the horizon slow
// enough to stop before what lies ahead.

#include <algorithm>
#include <cmath>

#include "core/config/domain.hpp"
#include "planning/costs/cost_terms.hpp"

namespace occloop {
namespace {

inline float wrapAngle(float a) {
  constexpr float kPi = static_cast<float>(M_PI), kTwoPi = static_cast<float>(2 * M_PI);
  while (a > kPi) a -= kTwoPi;
  while (a < -kPi) a += kTwoPi;
  return a;
}

// A route centreline (ego frame) for many projections: each candidate's poses are searched from
// the segment of its previous pose, moving to a neighbour while that one is nearer (poses move
// along the route, so a search takes a few steps instead of every segment).
class RouteProjector {
 public:
  explicit RouteProjector(const std::vector<Eigen::Vector2d>& line) {
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
      const Eigen::Vector2d d = line[i + 1] - line[i];
      if (d.squaredNorm() < 1e-12) continue;  // repeated vertices
      seg_.push_back({static_cast<float>(line[i].x()), static_cast<float>(line[i].y()), static_cast<float>(d.x()),
                      static_cast<float>(d.y()), static_cast<float>(1.0 / d.squaredNorm()),
                      static_cast<float>(std::atan2(d.y(), d.x()))});
    }
  }
  bool empty() const { return seg_.empty(); }
  // The segment nearest to the origin (where every candidate starts).
  int start() const {
    int best = 0;
    float best_d = INFINITY;
    for (int i = 0; i < static_cast<int>(seg_.size()); ++i) {
      const float d = distance2(i, 0.f, 0.f);
      if (d < best_d) best_d = d, best = i;
    }
    return best;
  }
  // Signed lateral offset (left positive) and heading error of a pose; `segment` is the search's
  // start and, on return, the segment found.
  void project(float x, float y, float yaw, int& segment, float& lateral, float& heading_error) const {
    float d = distance2(segment, x, y);
    for (bool moved = true; moved;) {
      moved = false;
      for (const int next : {segment + 1, segment - 1}) {
        if (next < 0 || next >= static_cast<int>(seg_.size())) continue;
        const float dn = distance2(next, x, y);
        if (dn < d) d = dn, segment = next, moved = true;
      }
    }
    const Segment& s = seg_[segment];
    const float cross = s.dx * (y - s.y) - s.dy * (x - s.x);
    lateral = std::copysign(std::sqrt(d), cross);
    heading_error = wrapAngle(yaw - s.heading);
  }

 private:
  struct Segment {
    float x, y, dx, dy, inv_len2, heading;
  };
  float distance2(int i, float x, float y) const {
    const Segment& s = seg_[i];
    const float t = std::clamp(((x - s.x) * s.dx + (y - s.y) * s.dy) * s.inv_len2, 0.f, 1.f);
    const float ex = x - (s.x + t * s.dx), ey = y - (s.y + t * s.dy);
    return ex * ex + ey * ey;
  }
  std::vector<Segment> seg_;
};

// Calls cost(candidate, pose, lateral, heading_error) for every pose of every candidate.
template <class F>
void forEachProjectedPose(const RouteProjector& route, const CandidateSet& c, F&& cost) {
  const int start = route.start();
  for (int i = 0; i < c.size(); ++i) {
    int segment = start;
    for (int k = 0; k < c.steps; ++k) {
      const int q = c.index(i, k);
      float lateral = 0.f, heading = 0.f;
      route.project(c.x[q], c.y[q], c.yaw[q], segment, lateral, heading);
      cost(i, lateral, heading);
    }
  }
}

class RouteTrackingCost : public CostTerm {
 public:
  RouteTrackingCost(const std::map<std::string, double>& params, double clamp) : clamp_(clamp) {
    ParamReader p(params, "cost term 'route_tracking'");
    lateral_weight_ = p.get("lateral_weight", 1.0, Domain::nonNegative());
    heading_weight_ = p.get("heading_weight", 4.0, Domain::nonNegative());
    dead_zone_ = p.get("dead_zone_m", 0.0, Domain::nonNegative());
    p.finish();
  }
  std::string name() const override { return "route_tracking"; }
  void evaluate(CostContext& ctx, const CandidateSet& c, std::vector<float>& out) const override {
    out.assign(c.size(), 0.f);
    const RouteProjector route(ctx.input().route_centreline);
    if (route.empty()) return;
    const auto lw = static_cast<float>(lateral_weight_), hw = static_cast<float>(heading_weight_);
    const auto dz = static_cast<float>(dead_zone_);
    forEachProjectedPose(route, c, [&](int i, float lateral, float heading) {
      const float off = std::max(0.f, std::abs(lateral) - dz);
      out[i] += clampPoseCost(lw * off * off + hw * heading * heading, clamp_);
    });
  }

 private:
  double clamp_, lateral_weight_, heading_weight_, dead_zone_;
};

class WrongSideCost : public CostTerm {
 public:
  WrongSideCost(const std::map<std::string, double>& params, double clamp) : clamp_(clamp) {
    ParamReader p(params, "cost term 'wrong_side'");
    half_width_ = p.get("lane_half_width_m", 1.6, Domain::nonNegative());
    p.finish();
  }
  std::string name() const override { return "wrong_side"; }
  void evaluate(CostContext& ctx, const CandidateSet& c, std::vector<float>& out) const override {
    out.assign(c.size(), 0.f);
    const RouteProjector route(ctx.input().route_centreline);
    if (route.empty()) return;
    const auto half = static_cast<float>(half_width_);
    forEachProjectedPose(route, c, [&](int i, float lateral, float) {
      const float over = std::max(0.f, lateral - half);
      out[i] += clampPoseCost(over * over, clamp_);
    });
  }

 private:
  double clamp_, half_width_;
};

class ConsistencyCost : public CostTerm {
 public:
  ConsistencyCost(const std::map<std::string, double>& params, double clamp) : clamp_(clamp) {
    ParamReader(params, "cost term 'consistency'").finish();
  }
  std::string name() const override { return "consistency"; }
  void evaluate(CostContext& ctx, const CandidateSet& c, std::vector<float>& out) const override {
    out.assign(c.size(), 0.f);
    const auto& previous = ctx.input().previous_plan;
    if (previous.empty()) return;
    // The previous plan at each pose's time (none past its end).
    std::vector<float> qx, qy;
    std::vector<bool> covered;
    for (int k = 0; k < c.steps; ++k) {
      const double t = (k + 1) * c.dt;
      Eigen::Vector3d before(0, 0, 0);  // the ego now
      bool found = false;
      for (const Eigen::Vector3d& p : previous) {
        if (p.x() >= t - 1e-9) {
          const double w = p.x() > before.x() ? (t - before.x()) / (p.x() - before.x()) : 1.0;
          qx.push_back(static_cast<float>(before.y() + w * (p.y() - before.y())));
          qy.push_back(static_cast<float>(before.z() + w * (p.z() - before.z())));
          found = true;
          break;
        }
        before = p;
      }
      covered.push_back(found);
      if (!found) qx.push_back(0.f), qy.push_back(0.f);
    }
    for (int i = 0; i < c.size(); ++i) {
      for (int k = 0; k < c.steps; ++k) {
        if (!covered[k]) continue;
        const int q = c.index(i, k);
        const float dx = c.x[q] - qx[k], dy = c.y[q] - qy[k];
        out[i] += clampPoseCost(dx * dx + dy * dy, clamp_);
      }
    }
  }

 private:
  double clamp_;
};

class StoppingCost : public CostTerm {
 public:
  StoppingCost(const std::map<std::string, double>& params, double clamp) : clamp_(clamp) {
    ParamReader p(params, "cost term 'stopping'");
    decel_ = p.get("decel_mps2", 3.0, Domain::openClosed(0, 100));
    p.finish();
  }
  std::string name() const override { return "stopping"; }
  void evaluate(CostContext& ctx, const CandidateSet& c, std::vector<float>& out) const override {
    out.assign(c.size(), 0.f);
    if (c.steps < 1) return;
    const EgoFootprint& fp = ctx.footprint();
    const int last = c.steps - 1;
    const LayerPrefixSum& occ = ctx.obstacle(last, c.dt);
    for (int i = 0; i < c.size(); ++i) {
      const int q = c.index(i, last);
      const double v = c.v[q], reach = v * v / (2.0 * decel_);
      if (reach < 0.25) continue;  // shorter than half a cell
      const double cy = std::cos(c.yaw[q]), sy = std::sin(c.yaw[q]);
      const double along = fp.center_ahead_of_rear_axle + 0.5 * fp.length + 0.5 * reach;  // front to stop
      const OrientedRect strip{c.x[q] + cy * along, c.y[q] + sy * along, cy, sy, 0.5 * reach, 0.5 * fp.width};
      out[i] = clampPoseCost(occ.sum(strip), clamp_);
    }
  }

 private:
  double clamp_, decel_;
};

}  // namespace

void registerRouteCostTerms(Registry<CostTermFactory>& r) {
  r.add("route_tracking", [](const auto& p, double clamp) { return std::make_unique<RouteTrackingCost>(p, clamp); });
  r.add("wrong_side", [](const auto& p, double clamp) { return std::make_unique<WrongSideCost>(p, clamp); });
  r.add("consistency", [](const auto& p, double clamp) { return std::make_unique<ConsistencyCost>(p, clamp); });
  r.add("stopping", [](const auto& p, double clamp) { return std::make_unique<StoppingCost>(p, clamp); });
}

}  // namespace occloop
