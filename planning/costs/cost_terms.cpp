#include "planning/costs/cost_terms.hpp"

#include "core/config/domain.hpp"
#include "planning/collision/box_collision.hpp"

#include <algorithm>
#include <cmath>

namespace occloop {

float CostTerm::evaluateOne(CostContext& ctx, const Trajectory& t, float initial_speed) const {
  CandidateSet one;
  one.steps = static_cast<int>(t.size());
  one.dt = t.size() > 0 ? t.points[0].t : 0.5;
  one.append(t, initial_speed);
  std::vector<float> out;
  prepare(ctx);
  evaluate(ctx, one, out);
  ctx.forgetCandidates();  // `one` dies here; its address may be reused by the next set
  return out.at(0);
}

namespace {


class SafetyCost : public CostTerm {
 public:
  SafetyCost(const std::map<std::string, double>& params, double clamp) : clamp_(clamp) {
    ParamReader p(params, "cost term 'safety'");
    margin_ = p.get("margin_m", 1.0, Domain::nonNegative());
    speed_scale_ = p.get("speed_scale", 1.0, Domain::nonNegative());
    p.finish();
  }
  std::string name() const override { return "safety"; }
  bool nonNegative() const override { return true; }
  void evaluate(CostContext& ctx, const CandidateSet& c, std::vector<float>& out) const override {
    const int n = c.size();
    out.assign(n, 0.f);
    const auto& geo = ctx.geometry(c);
    std::vector<float> base(n), grown(n);
    const RectShape plain = footprintShape(ctx.footprint()), enlarged = footprintShape(ctx.footprint(), margin_);
    for (int k = 0; k < c.steps; ++k) {
      const LayerPrefixSum& occ = ctx.obstacle(k, c.dt);
      occ.sumBatch(geo.step(k), plain, base.data());
      occ.sumBatch(geo.step(k), enlarged, grown.data());
      const float* v = geo.speed(k);
      const std::int32_t* cand = geo.candidateOf(k);
      const float scale = static_cast<float>(speed_scale_);
      for (int p = 0; p < n; ++p) out[cand[p]] += clampPoseCost(base[p] + grown[p] * scale * v[p], clamp_);
    }
  }

 private:
  double clamp_, margin_, speed_scale_;
};

class HeadwayCost : public CostTerm {
 public:
  HeadwayCost(const std::map<std::string, double>& params, double clamp) : clamp_(clamp) {
    ParamReader p(params, "cost term 'headway'");
    distance_ = p.get("distance_m", 10.0, Domain::nonNegative());
    p.finish();
  }
  std::string name() const override { return "headway"; }
  bool nonNegative() const override { return true; }
  void evaluate(CostContext& ctx, const CandidateSet& c, std::vector<float>& out) const override {
    const int n = c.size();
    out.assign(n, 0.f);
    const auto& geo = ctx.geometry(c);
    std::vector<float> sums(n);
    const RectShape ahead = footprintShape(ctx.footprint(), 0.0, distance_);
    for (int k = 0; k < c.steps; ++k) {
      ctx.obstacleOnDrivable(k, c.dt).sumBatch(geo.step(k), ahead, sums.data());
      const std::int32_t* cand = geo.candidateOf(k);
      for (int p = 0; p < n; ++p) out[cand[p]] += clampPoseCost(sums[p], clamp_);
    }
  }

 private:
  double clamp_, distance_;
};

// A per-pose term on one of the context's static layers under the footprint.
class StaticLayerCost : public CostTerm {
 public:
  using Channel = std::vector<float> CostContext::StaticSums::*;
  StaticLayerCost(std::string name, double clamp, Channel channel, double lane_radius = 0.0)
      : name_(std::move(name)), clamp_(clamp), channel_(channel), lane_radius_(lane_radius) {}
  std::string name() const override { return name_; }
  bool nonNegative() const override { return true; }
  void prepare(CostContext& ctx) const override {
    if (lane_radius_ > 0) ctx.setLaneRadius(lane_radius_);
  }
  void evaluate(CostContext& ctx, const CandidateSet& c, std::vector<float>& out) const override {
    const int n = c.size();
    out.assign(n, 0.f);
    const auto& geo = ctx.geometry(c);
    const std::vector<float>& sums = ctx.staticFootprintSums(c).*channel_;
    for (int k = 0; k < c.steps; ++k) {
      const std::int32_t* cand = geo.candidateOf(k);
      const float* s = sums.data() + static_cast<std::size_t>(k) * n;
      for (int p = 0; p < n; ++p) out[cand[p]] += clampPoseCost(s[p], clamp_);
    }
  }

 private:
  std::string name_;
  double clamp_;
  Channel channel_;
  double lane_radius_;
};

class ComfortCost : public CostTerm {
 public:
  ComfortCost(const std::map<std::string, double>& params, double) {
    ParamReader p(params, "cost term 'comfort'");
    lat_ = p.get("max_lateral_accel", 3.0, Domain::positive());
    lon_ = p.get("max_longitudinal_accel", 3.0, Domain::positive());
    jerk_ = p.get("max_jerk", 1.0, Domain::positive());
    curvature_rate_weight_ = p.get("curvature_rate_weight", 0.0, Domain::nonNegative());
    from_ego_speed_ = p.get("from_ego_speed", 1.0, Domain::closed(0, 1)) != 0.0;
    from_ego_acceleration_ = p.get("from_ego_acceleration", 0.0, Domain::closed(0, 1)) != 0.0;
    p.finish();
  }
  std::string name() const override { return "comfort"; }
  bool nonNegative() const override { return true; }
  void evaluate(CostContext& ctx, const CandidateSet& c, std::vector<float>& out) const override {
    const int n = c.size();
    out.assign(n, 0.f);
    const double inv_dt = 1.0 / c.dt;
    const double ego_speed = ctx.input().ego.speed;
    const bool curvature = curvature_rate_weight_ != 0.0;  // the path terms only when weighted
    for (int i = 0; i < n; ++i) {
      double max_lat = 0, max_lon = 0, max_jerk = 0, max_dk = 0;
      // The first acceleration is taken from the ego's actual speed, so a candidate that starts at
      // another speed pays for the jump (from_ego_speed: 0 uses the candidate's own initial speed).
      double prev_v = from_ego_speed_ ? ego_speed : c.initial_speed[i], prev_yaw = 0, prev_k = 0;
      // The first jerk from the ego's current acceleration where asked (ST-P3 starts at the second).
      double prev_a = from_ego_acceleration_ ? ctx.input().ego.acceleration : 0.0;
      bool have_k = false;
      double px = 0, py = 0;
      const int q0 = c.index(i, 0);
      for (int k = 0; k < c.steps; ++k) {
        const int q = q0 + k;
        const double v = c.v[q], yaw = c.yaw[q];
        const double dyaw = wrapDiff(yaw, prev_yaw);
        const double a_lon = (v - prev_v) * inv_dt;
        max_lat = std::max(max_lat, std::abs(0.5 * (v + prev_v) * dyaw * inv_dt));
        max_lon = std::max(max_lon, std::abs(a_lon));
        if (k > 0 || from_ego_acceleration_) max_jerk = std::max(max_jerk, std::abs(a_lon - prev_a) * inv_dt);
        if (curvature) {
          const double ddx = c.x[q] - px, ddy = c.y[q] - py;
          const double ds = std::sqrt(ddx * ddx + ddy * ddy);
          if (ds > 1e-3) {
            const double kappa = dyaw / ds;
            if (have_k) max_dk = std::max(max_dk, std::abs(kappa - prev_k) / ds);
            prev_k = kappa;
            have_k = true;
          }
          px = c.x[q];
          py = c.y[q];
        }
        prev_v = v;
        prev_yaw = yaw;
        prev_a = a_lon;
      }
      const double a = std::clamp(max_lat - lat_, 0.0, 30.0), b = std::clamp(max_lon - lon_, 0.0, 30.0),
                   j = std::clamp(max_jerk - jerk_, 0.0, 20.0);
      out[i] = static_cast<float>(a * a + b * b + j * j + curvature_rate_weight_ * max_dk);
    }
  }

 private:
  static double wrapDiff(double a, double b) {
    double d = a - b;  // consecutive headings differ by far less than a turn: two branches suffice
    if (d > M_PI) d -= 2 * M_PI;
    if (d < -M_PI) d += 2 * M_PI;
    return d;
  }
  double lat_, lon_, jerk_, curvature_rate_weight_;
  bool from_ego_speed_ = true, from_ego_acceleration_ = false;
};

// Exact ego-box vs obstacle-box checks (FCL) where the input carries boxes: per pose, 1 for each
// obstacle box (moved with its velocity to the pose's time) that the rotated ego box intersects.
class BoxCollisionCost : public CostTerm {
 public:
  BoxCollisionCost(const std::map<std::string, double>& params, double clamp) : clamp_(clamp) {
    ParamReader p(params, "cost term 'box_collision'");
    height_ = p.get("ego_height_m", 1.56, Domain::openClosed(0, 10));
    p.finish();
  }
  std::string name() const override { return "box_collision"; }
  bool nonNegative() const override { return true; }
  void evaluate(CostContext& ctx, const CandidateSet& c, std::vector<float>& out) const override {
    const int n = c.size();
    out.assign(n, 0.f);
    const auto& boxes = ctx.input().boxes;
    if (boxes.empty()) return;
    const EgoFootprint& fp = ctx.footprint();
    const double reach = 0.5 * std::hypot(fp.length, fp.width);
    for (int k = 0; k < c.steps; ++k) {
      const double t = (k + 1) * c.dt;
      std::vector<Box3D> moved;
      std::vector<double> radius;
      for (const Box3D& b : boxes) {
        Box3D m = b;
        if (b.hasVelocity()) m.center += b.velocity * t;
        moved.push_back(m);
        radius.push_back(0.5 * std::hypot(b.length(), b.width()));
      }
      for (int i = 0; i < n; ++i) {
        const int q = c.index(i, k);
        Box3D ego;
        const double yaw = c.yaw[q];
        ego.size = {fp.length, fp.width, height_};
        ego.rotation = quaternionFromYaw(yaw);
        ego.center = {c.x[q] + std::cos(yaw) * fp.center_ahead_of_rear_axle,
                      c.y[q] + std::sin(yaw) * fp.center_ahead_of_rear_axle, 0.5 * height_};
        float hits = 0;
        for (std::size_t b = 0; b < moved.size(); ++b) {
          if ((moved[b].center.head<2>() - ego.center.head<2>()).norm() > reach + radius[b]) continue;
          Box3D flat = moved[b];  // compare footprints: both boxes span the same heights
          flat.center.z() = ego.center.z();
          flat.size.z() = ego.size.z();
          hits += boxesCollide(ego, flat) ? 1.f : 0.f;
        }
        out[i] += clampPoseCost(hits, clamp_);
      }
    }
  }

 private:
  double clamp_, height_;
};

class SpeedLimitCost : public CostTerm {
 public:
  SpeedLimitCost(const std::map<std::string, double>& params, double clamp) : clamp_(clamp) {
    ParamReader p(params, "cost term 'speed_limit'");
    limit_ = p.get("limit_mps", 13.9, Domain::positive());
    p.finish();
  }
  std::string name() const override { return "speed_limit"; }
  bool nonNegative() const override { return true; }
  void evaluate(CostContext&, const CandidateSet& c, std::vector<float>& out) const override {
    const int n = c.size();
    out.assign(n, 0.f);
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < c.steps; ++k) {
        const float over = std::max(0.f, c.v[c.index(i, k)] - static_cast<float>(limit_));
        out[i] += clampPoseCost(over * over, clamp_);
      }
    }
  }

 private:
  double clamp_, limit_;
};

class LearnedVolumeCost : public CostTerm {
 public:
  LearnedVolumeCost(const std::map<std::string, double>& params, double clamp) : clamp_(clamp) {
    ParamReader p(params, "cost term 'learned_volume'");
    factor_ = p.get("factor", 100.0, Domain::nonNegative());
    volume_clamp_ = p.get("volume_clamp", 1000.0, Domain::positive());
    p.finish();
  }
  std::string name() const override { return "learned_volume"; }
  bool nonNegative() const override { return true; }
  void evaluate(CostContext& ctx, const CandidateSet& c, std::vector<float>& out) const override {
    const CostVolume* volume = ctx.costVolume();
    if (!volume) {
      throw std::invalid_argument("cost term 'learned_volume' needs the planner's cost_volume model (cost_volume.name)");
    }
    if (volume->steps < c.steps) {
      throw std::invalid_argument("cost term 'learned_volume': the cost volume has " + std::to_string(volume->steps) +
                                  " maps, the candidates " + std::to_string(c.steps) + " poses");
    }
    const int n = c.size();
    out.assign(n, 0.f);
    const auto hi = static_cast<float>(volume_clamp_), f = static_cast<float>(factor_);
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < c.steps; ++k) {
        const int q = c.index(i, k);
        out[i] += clampPoseCost(f * std::clamp(volume->at(k, volume->cellOf(c.x[q], c.y[q])), 0.f, hi), clamp_);
      }
    }
  }

 private:
  double clamp_, factor_, volume_clamp_;
};

class ProgressCost : public CostTerm {
 public:
  ProgressCost(const std::map<std::string, double>& params, double) {
    ParamReader p(params, "cost term 'progress'");
    target_weight_ = p.get("target_weight", 1.0, Domain::nonNegative());
    p.finish();
  }
  std::string name() const override { return "progress"; }
  void evaluate(CostContext& ctx, const CandidateSet& c, std::vector<float>& out) const override {
    const int n = c.size();
    out.assign(n, 0.f);
    const auto& target = ctx.input().target;
    for (int i = 0; i < n; ++i) {
      float forward = 0.f;
      for (int k = 0; k < c.steps; ++k) forward = std::max(forward, c.x[c.index(i, k)]);
      out[i] = -forward;
      if (target) {
        const int q = c.index(i, c.steps - 1);
        out[i] += static_cast<float>(target_weight_ * std::hypot(c.x[q] - target->x(), c.y[q] - target->y()));
      }
    }
  }

 private:
  double target_weight_;
};

}  // namespace

Registry<CostTermFactory>& costTermRegistry() {
  static Registry<CostTermFactory> registry("cost term");
  return registry;
}

void registerBuiltinCostTerms() {
  auto& r = costTermRegistry();
  r.add("safety", [](const auto& p, double clamp) { return std::make_unique<SafetyCost>(p, clamp); });
  r.add("headway", [](const auto& p, double clamp) { return std::make_unique<HeadwayCost>(p, clamp); });
  r.add("drivable", [](const auto& p, double clamp) -> std::unique_ptr<CostTerm> {
    ParamReader(p, "cost term 'drivable'").finish();
    return std::make_unique<StaticLayerCost>("drivable", clamp, &CostContext::StaticSums::non_drivable);
  });
  r.add("lane_divider", [](const auto& p, double clamp) -> std::unique_ptr<CostTerm> {
    ParamReader reader(p, "cost term 'lane_divider'");
    const double radius = reader.get("radius_m", 1.0, Domain::openClosed(0, 20));
    reader.finish();
    if (!(radius > 0)) throw std::invalid_argument("cost term 'lane_divider': radius_m must be positive");
    return std::make_unique<StaticLayerCost>("lane_divider", clamp, &CostContext::StaticSums::lane, radius);
  });
  r.add("comfort", [](const auto& p, double clamp) { return std::make_unique<ComfortCost>(p, clamp); });
  r.add("progress", [](const auto& p, double clamp) { return std::make_unique<ProgressCost>(p, clamp); });
  r.add("box_collision", [](const auto& p, double clamp) { return std::make_unique<BoxCollisionCost>(p, clamp); });
  r.add("learned_volume", [](const auto& p, double clamp) { return std::make_unique<LearnedVolumeCost>(p, clamp); });
  r.add("speed_limit", [](const auto& p, double clamp) { return std::make_unique<SpeedLimitCost>(p, clamp); });
  registerRouteCostTerms(r);
}

std::vector<CostTermSpec> defaultCostTerms() {
  return {{"safety", 1.0, 100.0, {}},   {"headway", 1.0, 100.0, {}}, {"drivable", 5.0, 100.0, {}},
          {"lane_divider", 1.0, 100.0, {}}, {"comfort", 0.1, 100.0, {}}, {"progress", 0.5, 100.0, {}}};
}

std::vector<std::string> costTermNames() {
  registerBuiltinCostTerms();
  return costTermRegistry().names();
}

std::unique_ptr<CostTerm> makeCostTerm(const CostTermSpec& spec) {
  registerBuiltinCostTerms();
  return costTermRegistry().get(spec.name)(spec.params, spec.clamp);
}

}  // namespace occloop
