// The cost terms for driving a route (formulas in cost_terms.hpp): tracking the route's lane,
// staying off the lanes left of it, slowing for its curves, keeping to the previous plan, and
// ending the horizon slow enough to stop before what lies ahead.

#include <algorithm>
#include <cmath>

#include "core/config/domain.hpp"
#include "planning/costs/cost_terms.hpp"
#include "planning/costs/route_projector.hpp"

namespace occloop {
namespace {

// The fastest speed at each arc length of the route from which the ego can still brake at `decel`
// to every curve's speed ahead: v_curve(s) = sqrt(a_lat / kappa(s)), kappa the heading change
// over [s - window, s + window] divided by 2 window; envelope(s) = min over s' >= s of
// sqrt(v_curve(s')^2 + 2 decel (s' - s)), the curvature taken at the line's vertices.
class CurveSpeedEnvelope {
 public:
  CurveSpeedEnvelope(const RouteProjector& route, double a_lat, double decel, double window)
      : route_(route), decel_(decel) {
    const int n = route.segments();
    for (int j = 0; j < n; ++j) arc_.push_back(route.startArc(j));
    arc_.push_back(route.startArc(n - 1) + route.length(n - 1));
    speed_.resize(arc_.size());
    for (std::size_t j = 0; j < arc_.size(); ++j) {
      const double turn = std::abs(RouteProjector::wrapAngle(headingAt(arc_[j] + window) - headingAt(arc_[j] - window)));
      const double kappa = turn / (2.0 * window);
      speed_[j] = kappa > 1e-6 ? std::min(kNoBound, std::sqrt(a_lat / kappa)) : kNoBound;
    }
    for (int j = static_cast<int>(arc_.size()) - 2; j >= 0; --j) {
      const double reach = speed_[j + 1] * speed_[j + 1] + 2.0 * decel * (arc_[j + 1] - arc_[j]);
      speed_[j] = std::min(speed_[j], std::sqrt(reach));
    }
  }
  // The envelope at arc length s: braking at decel to the next vertex's envelope (beyond the
  // last vertex, the last one's).
  float at(float s) const {
    const auto next = std::lower_bound(arc_.begin(), arc_.end(), static_cast<double>(s));
    if (next == arc_.end()) return static_cast<float>(speed_.back());
    const std::size_t j = next - arc_.begin();
    return static_cast<float>(std::sqrt(speed_[j] * speed_[j] + 2.0 * decel_ * (arc_[j] - s)));
  }

 private:
  static constexpr double kNoBound = 1e3;  // m/s: a straight route bounds nothing
  // The heading of the segment holding arc length s (the first or last one beyond the ends).
  float headingAt(double s) const {
    const auto hi = std::upper_bound(arc_.begin(), arc_.begin() + route_.segments(), s);
    const int j = std::max(0, static_cast<int>(hi - arc_.begin()) - 1);
    return route_.heading(j);
  }
  const RouteProjector& route_;
  double decel_;
  std::vector<double> arc_, speed_;  // per vertex: arc length, envelope
};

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
  bool nonNegative() const override { return true; }
  void evaluate(CostContext& ctx, const CandidateSet& c, std::vector<float>& out) const override {
    out.assign(c.size(), 0.f);
    const auto& route = ctx.routeProjection(c);
    if (route.lateral.empty()) return;
    const auto lw = static_cast<float>(lateral_weight_), hw = static_cast<float>(heading_weight_);
    const auto dz = static_cast<float>(dead_zone_);
    for (int i = 0; i < c.size(); ++i) {
      for (int k = 0; k < c.steps; ++k) {
        const int q = c.index(i, k);
        const float off = std::max(0.f, std::abs(route.lateral[q]) - dz), e = route.heading_error[q];
        out[i] += clampPoseCost(lw * off * off + hw * e * e, clamp_);
      }
    }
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
  bool nonNegative() const override { return true; }
  void evaluate(CostContext& ctx, const CandidateSet& c, std::vector<float>& out) const override {
    out.assign(c.size(), 0.f);
    const auto& route = ctx.routeProjection(c);
    if (route.lateral.empty()) return;
    const auto half = static_cast<float>(half_width_);
    for (int i = 0; i < c.size(); ++i) {
      for (int k = 0; k < c.steps; ++k) {
        const float over = std::max(0.f, route.lateral[c.index(i, k)] - half);
        out[i] += clampPoseCost(over * over, clamp_);
      }
    }
  }

 private:
  double clamp_, half_width_;
};

class CurveSpeedCost : public CostTerm {
 public:
  CurveSpeedCost(const std::map<std::string, double>& params, double clamp) : clamp_(clamp) {
    ParamReader p(params, "cost term 'curve_speed'");
    lateral_accel_ = p.get("lateral_accel_mps2", 2.5, Domain::openClosed(0, 100));
    decel_ = p.get("decel_mps2", 2.0, Domain::openClosed(0, 100));
    window_ = p.get("window_m", 4.0, Domain::openClosed(0, 1000));
    p.finish();
  }
  std::string name() const override { return "curve_speed"; }
  bool nonNegative() const override { return true; }
  void evaluate(CostContext& ctx, const CandidateSet& c, std::vector<float>& out) const override {
    out.assign(c.size(), 0.f);
    const auto& projection = ctx.routeProjection(c);
    if (projection.arc.empty()) return;
    const RouteProjector route(ctx.input().route_centreline);
    const CurveSpeedEnvelope envelope(route, lateral_accel_, decel_, window_);
    for (int i = 0; i < c.size(); ++i) {
      for (int k = 0; k < c.steps; ++k) {
        const int q = c.index(i, k);
        const float over = std::max(0.f, c.v[q] - envelope.at(projection.arc[q]));
        out[i] += clampPoseCost(over * over, clamp_);
      }
    }
  }

 private:
  double clamp_, lateral_accel_, decel_, window_;
};

class ConsistencyCost : public CostTerm {
 public:
  ConsistencyCost(const std::map<std::string, double>& params, double clamp) : clamp_(clamp) {
    ParamReader(params, "cost term 'consistency'").finish();
  }
  std::string name() const override { return "consistency"; }
  bool nonNegative() const override { return true; }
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
    every_pose_ = p.get("every_pose", 0.0, Domain::closed(0, 1)) != 0.0;
    p.finish();
  }
  std::string name() const override { return "stopping"; }
  bool nonNegative() const override { return true; }
  void evaluate(CostContext& ctx, const CandidateSet& c, std::vector<float>& out) const override {
    out.assign(c.size(), 0.f);
    if (c.steps < 1) return;
    const int last = c.steps - 1;
    for (int k = every_pose_ ? 0 : last; k <= last; ++k) addPose(ctx, c, k, out);
  }

 private:
  // Adds pose k's value to every candidate's: the obstacle cells of pose k's layer in the strip
  // of the ego's width from its front there to its stopping distance.
  void addPose(CostContext& ctx, const CandidateSet& c, int k, std::vector<float>& out) const {
    const EgoFootprint& fp = ctx.footprint();
    const LayerPrefixSum& occ = ctx.obstacle(k, c.dt);
    const NonzeroCounts& any = ctx.obstacleCounts();
    for (int i = 0; i < c.size(); ++i) {
      const int q = c.index(i, k);
      const double v = c.v[q], reach = v * v / (2.0 * decel_);
      if (reach < 0.25) continue;  // shorter than half a cell
      const double cy = std::cos(c.yaw[q]), sy = std::sin(c.yaw[q]);
      const double along = fp.center_ahead_of_rear_axle + 0.5 * fp.length + 0.5 * reach;  // front to stop
      const OrientedRect strip{c.x[q] + cy * along, c.y[q] + sy * along, cy, sy, 0.5 * reach, 0.5 * fp.width};
      if (!any.anyNear(strip)) continue;  // only free cells: 0
      out[i] += clampPoseCost(occ.sum(strip), clamp_);
    }
  }

  double clamp_, decel_;
  bool every_pose_ = false;
};

}  // namespace

void registerRouteCostTerms(Registry<CostTermFactory>& r) {
  r.add("route_tracking", [](const auto& p, double clamp) { return std::make_unique<RouteTrackingCost>(p, clamp); });
  r.add("wrong_side", [](const auto& p, double clamp) { return std::make_unique<WrongSideCost>(p, clamp); });
  r.add("curve_speed", [](const auto& p, double clamp) { return std::make_unique<CurveSpeedCost>(p, clamp); });
  r.add("consistency", [](const auto& p, double clamp) { return std::make_unique<ConsistencyCost>(p, clamp); });
  r.add("stopping", [](const auto& p, double clamp) { return std::make_unique<StoppingCost>(p, clamp); });
}

}  // namespace occloop
