#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/config/yaml_config.hpp"

#include "core/config/horizon.hpp"
#include "planning/planners/planner.hpp"
#include "planning/planners/pdm_planner.hpp"

namespace occloop {
namespace {
double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Why `p.pruning` cannot bound the total ("" where it can): each pruned term is configured, >= 0
// with a weight >= 0, and not scaled over all candidates by a normalization.
std::string pruningProblem(const SamplingPlannerParams& p) {
  for (const auto& name : p.pruning.terms) {
    const auto spec = std::find_if(p.costs.begin(), p.costs.end(), [&](const auto& s) { return s.name == name; });
    if (spec == p.costs.end()) return "pruning.terms names '" + name + "', not a configured cost term";
    if (!makeCostTerm(*spec)->nonNegative() || !(spec->weight >= 0)) {
      return "pruning.terms names '" + name + "', which can be negative (a pruned term must be >= 0 to bound the total)";
    }
    const auto& normalized = p.normalization.terms;
    if (p.normalization.strategy != "none" && std::find(normalized.begin(), normalized.end(), name) != normalized.end()) {
      return "pruning.terms names '" + name + "', which normalization '" + p.normalization.strategy +
             "' scales over all candidates (prune only unnormalized terms)";
    }
  }
  return "";
}
}  // namespace

SamplingPlanner::SamplingPlanner(SamplingPlannerParams params) : params_(std::move(params)) {
  sampler_ = makeSampler(params_.sampler);
  if (params_.costs.empty()) throw std::invalid_argument("sampling planner: no cost terms configured");
  for (const auto& spec : params_.costs) {
    terms_.push_back(makeCostTerm(spec));
    const auto& t = params_.normalization.terms;
    normalized_.push_back(std::find(t.begin(), t.end(), spec.name) != t.end());
    const auto& p = params_.pruning.terms;
    pruned_.push_back(std::find(p.begin(), p.end(), spec.name) != p.end());
  }
  for (const auto& t : params_.normalization.terms) {
    const bool configured =
        std::any_of(params_.costs.begin(), params_.costs.end(), [&](const auto& s) { return s.name == t; });
    if (!configured) throw std::invalid_argument("sampling planner: normalization names '" + t + "', not a configured cost term");
  }
  normalization_ = makeNormalization(params_.normalization.strategy);
  for (const bool normalized : normalized_) scaled_.push_back(normalized && normalization_->name() != "none");
  if (const std::string why = pruningProblem(params_); !why.empty()) throw std::invalid_argument("sampling planner: " + why);
  refiner_ = makeRefiner(params_.refiner);
  const bool volume_term =
      std::any_of(params_.costs.begin(), params_.costs.end(), [](const auto& s) { return s.name == "learned_volume"; });
  cost_volume_model_ = makeCostVolumeModel(params_.cost_volume);
  if (volume_term != (cost_volume_model_ != nullptr)) {
    throw std::invalid_argument(volume_term ? "sampling planner: cost term 'learned_volume' needs a cost_volume model"
                                            : "sampling planner: cost_volume '" + params_.cost_volume.name +
                                                  "' is given but no cost term 'learned_volume' reads it");
  }
}

std::unique_ptr<CostVolume> SamplingPlanner::predictCostVolume(const PlanningInput& input) const {
  if (!cost_volume_model_) return nullptr;
  auto volume = std::make_unique<CostVolume>(cost_volume_model_->predict(input));
  volume->validate();
  return volume;
}

void SamplingPlanner::scoreTerm(CostContext& ctx, std::size_t t, const CandidateSet& c, std::vector<float>& v,
                                CostBreakdown& out) const {
  const auto t0 = std::chrono::steady_clock::now();
  terms_[t]->evaluate(ctx, c, v);
  out.term_ms[t] += msSince(t0);
  if (normalized_[t]) normalization_->apply(ctx, c, v);
  const float w = static_cast<float>(params_.costs[t].weight);
  for (float& x : v) x *= w;
}

void SamplingPlanner::startScoring(CostContext& ctx, const std::vector<float>& values, CostBreakdown& out) const {
  out.terms = termNames();
  out.values.assign(terms_.size(), values);
  out.term_ms.assign(terms_.size(), 0.0);
  for (const auto& term : terms_) term->prepare(ctx);
}

float SamplingPlanner::sumTerms(const CostBreakdown& costs, int i, bool with_pruned) const {
  float total = 0.f;
  for (std::size_t t = 0; t < terms_.size(); ++t) {
    if (with_pruned || !pruned_[t]) total += costs.values[t][i];
  }
  return total;
}

void SamplingPlanner::score(CostContext& ctx, const CandidateSet& c, CostBreakdown& out) const {
  const int n = c.size();
  startScoring(ctx, {}, out);
  for (std::size_t t = 0; t < terms_.size(); ++t) scoreTerm(ctx, t, c, out.values[t], out);
  out.total.assign(n, 0.f);
  for (int i = 0; i < n; ++i) out.total[i] = sumTerms(out, i, true);
  out.scored = n;
}

void SamplingPlanner::scorePruned(CostContext& ctx, const CandidateSet& c, const std::vector<int>& allowed,
                                  CostBreakdown& out) const {
  if (params_.pruning.terms.empty()) return score(ctx, c, out);
  const int n = c.size();
  constexpr float kNotScored = std::numeric_limits<float>::quiet_NaN();
  startScoring(ctx, std::vector<float>(n, kNotScored), out);
  // Only the allowed candidates are scored: the other terms on all of them first, except that a
  // term a normalization scales over the candidates is scored on every candidate, as score() does.
  std::vector<float> v;
  const CandidateSet allowed_set = c.subset(allowed);
  for (std::size_t t = 0; t < terms_.size(); ++t) {
    if (pruned_[t]) continue;
    if (scaled_[t]) {
      scoreTerm(ctx, t, c, out.values[t], out);
      continue;
    }
    scoreTerm(ctx, t, allowed_set, v, out);
    for (std::size_t j = 0; j < allowed.size(); ++j) out.values[t][allowed[j]] = v[j];
  }
  // The total without the pruned terms bounds the total from below: they are >= 0, and adding a
  // value >= 0, or the same value to a larger sum, never lowers a float sum. A NaN bound is a NaN
  // total, which no argmin takes.
  std::vector<float> bound(n);
  std::vector<int> order;
  for (int i : allowed) {
    bound[i] = sumTerms(out, i, false);
    if (!std::isnan(bound[i])) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return bound[a] < bound[b]; });
  out.total.assign(n, kNotScored);
  out.scored = 0;
  float best = std::numeric_limits<float>::infinity();
  std::size_t next = 0;
  for (std::size_t batch = params_.pruning.first_batch; next < order.size() && !(bound[order[next]] > best); batch *= 2) {
    std::vector<int> ids;
    while (next < order.size() && ids.size() < batch && !(bound[order[next]] > best)) ids.push_back(order[next++]);
    const CandidateSet part = c.subset(ids);
    ctx.forgetCandidates();  // the caches hold the last set's poses
    for (std::size_t t = 0; t < terms_.size(); ++t) {
      if (!pruned_[t]) continue;
      scoreTerm(ctx, t, part, v, out);
      for (std::size_t j = 0; j < ids.size(); ++j) out.values[t][ids[j]] = v[j];
    }
    for (int i : ids) {
      out.total[i] = sumTerms(out, i, true);
      if (std::isfinite(out.total[i]) && out.total[i] < best) best = out.total[i];  // as plan()'s argmin
    }
    out.scored += static_cast<int>(ids.size());
  }
  ctx.forgetCandidates();
}

std::vector<float> SamplingPlanner::rawTermValues(CostContext& ctx, const Trajectory& t, float initial_speed) const {
  std::vector<float> out;
  for (const auto& term : terms_) out.push_back(term->evaluateOne(ctx, t, initial_speed));
  return out;
}

std::vector<std::vector<float>> SamplingPlanner::termFeatures(CostContext& ctx, const CandidateSet& c) const {
  std::vector<std::vector<float>> out(terms_.size());
  for (const auto& term : terms_) term->prepare(ctx);
  for (std::size_t t = 0; t < terms_.size(); ++t) {
    terms_[t]->evaluate(ctx, c, out[t]);
    if (normalized_[t]) normalization_->apply(ctx, c, out[t]);
  }
  return out;
}

std::vector<std::string> SamplingPlanner::termNames() const {
  std::vector<std::string> names;
  for (const auto& t : terms_) names.push_back(t->name());
  return names;
}

namespace {

// "<key>: steps S, dt D" against the horizon; throws std::invalid_argument naming the key.
void checkStepsAndDt(const std::string& key, int steps, double dt, const Horizon& horizon) {
  if (Horizon{steps, dt} == horizon) return;
  throw std::invalid_argument(fmt::format("{} plans {} x {:g} s (steps {}, dt {:g}), not the horizon's {}", key, steps, dt,
                                          steps, dt, horizon.text()));
}

}  // namespace

void SamplingPlanner::checkHorizon(const Horizon& horizon) const {
  const Horizon own = sampler_->horizon();
  checkStepsAndDt("params.sampler." + params_.sampler.name, own.steps, own.dt, horizon);
}

Plan SamplingPlanner::plan(const PlanningInput& input) const {
  input.validate();
  auto t0 = std::chrono::steady_clock::now();
  Plan plan;
  plan.candidates = sampler_->sample(input);
  plan.timings_ms["sample"] = msSince(t0);
  plan.allowed = params_.command_selection == "final_offset" ? candidatesByFinalOffset(plan.candidates, input.command)
                                                              : candidatesForCommand(plan.candidates, input.command);
  t0 = std::chrono::steady_clock::now();
  CostContext ctx(input, params_.footprint);
  const std::unique_ptr<CostVolume> volume = predictCostVolume(input);
  ctx.setCostVolume(volume.get());
  if (volume) {
    plan.timings_ms["cost_volume"] = msSince(t0);
    t0 = std::chrono::steady_clock::now();
  }
  scorePruned(ctx, plan.candidates, plan.allowed, plan.costs);
  plan.timings_ms["score"] = msSince(t0);
  for (std::size_t t = 0; t < plan.costs.terms.size(); ++t) {
    plan.timings_ms["term:" + plan.costs.terms[t]] = plan.costs.term_ms[t];
  }
  float best = std::numeric_limits<float>::infinity();
  for (int i : plan.allowed) {
    if (std::isfinite(plan.costs.total[i]) && plan.costs.total[i] < best) {
      best = plan.costs.total[i];
      plan.chosen = i;
    }
  }
  if (plan.allowed.empty()) throw std::logic_error("sampling planner: the command allowed no candidate");
  if (plan.chosen < 0) {
    throw std::runtime_error(fmt::format("sampling planner: none of the {} allowed candidates has a finite cost (a cost "
                                         "term's weight, clamp or parameters overflow)", plan.allowed.size()));
  }
  plan.selected = plan.candidates.trajectory(plan.chosen);
  t0 = std::chrono::steady_clock::now();
  plan.trajectory = refiner_->refine(ctx, plan.selected, plan.candidates.initial_speed[plan.chosen]);
  plan.timings_ms["refine"] = msSince(t0);
  return plan;
}

Trajectory rollOut(double v0, double accel, double yaw_rate, int steps, double dt) {
  Trajectory t;
  double x = 0, y = 0, yaw = 0, v = std::max(0.0, v0);
  const int sub = 10;
  const double h = dt / sub;
  for (int k = 0; k < steps; ++k) {
    for (int s = 0; s < sub; ++s) {
      const double v_next = std::max(0.0, v + accel * h);
      const double v_mid = 0.5 * (v + v_next);
      const double yaw_mid = yaw + 0.5 * yaw_rate * h * (v_mid > 0 ? 1.0 : 0.0);
      x += v_mid * h * std::cos(yaw_mid);
      y += v_mid * h * std::sin(yaw_mid);
      if (v_mid > 0) yaw += yaw_rate * h;
      v = v_next;
    }
    t.points.push_back({(k + 1) * dt, x, y, yaw, v});
  }
  return t;
}

namespace {

struct BaselineParams {
  int steps = Horizon::kStp3Steps;
  double dt = Horizon::kStp3Dt;
  double deceleration = 3.0;  // stop: m/s^2
  template <class A>
  void visit(A& a) {
    a("steps", steps, Domain::closed(1, 100));
    a("dt", dt, Domain::openClosed(0, 10));
    a("deceleration", deceleration, Domain::positive());
  }
};

class ConstantVelocityPlanner : public Planner {
 public:
  explicit ConstantVelocityPlanner(BaselineParams p) : p_(p) {}
  std::string name() const override { return "constant_velocity"; }
  void checkHorizon(const Horizon& h) const override { checkStepsAndDt("params", p_.steps, p_.dt, h); }
  Plan plan(const PlanningInput& input) const override {
    input.validate();
    Plan plan;
    plan.trajectory = plan.selected = rollOut(input.ego.speed, 0.0, input.ego.yaw_rate, p_.steps, p_.dt);
    return plan;
  }

 private:
  BaselineParams p_;
};

class StopPlanner : public Planner {
 public:
  explicit StopPlanner(BaselineParams p) : p_(p) {}
  std::string name() const override { return "stop"; }
  void checkHorizon(const Horizon& h) const override { checkStepsAndDt("params", p_.steps, p_.dt, h); }
  Plan plan(const PlanningInput& input) const override {
    input.validate();
    Plan plan;
    plan.trajectory = plan.selected = rollOut(input.ego.speed, -std::abs(p_.deceleration), 0.0, p_.steps, p_.dt);
    return plan;
  }

 private:
  BaselineParams p_;
};

// nuPlan's log-future planner: the logged ego's future as the plan (the heading of each pose
// along the path to it, the speed of its step), standing where the log ends within the horizon or
// where its poses lie behind the ego (an ego that overran the log's stop). Only loops on logs give
// the input a logged future.
class LogFuturePlanner : public Planner {
 public:
  explicit LogFuturePlanner(BaselineParams p) : p_(p) {}
  std::string name() const override { return "log_future"; }
  bool needsExpertFuture() const override { return true; }
  void checkHorizon(const Horizon& h) const override { checkStepsAndDt("params", p_.steps, p_.dt, h); }
  Plan plan(const PlanningInput& input) const override {
    input.validate();
    if (input.expert_future.empty()) throw std::invalid_argument("log_future: the input has no logged future");
    Plan plan;
    double x = 0, y = 0, yaw = 0, v = input.ego.speed;
    for (int k = 0; k < p_.steps; ++k) {
      const double t = (k + 1) * p_.dt;
      // A logged pose the ego has passed (behind it) is not driven back to: it stands instead of
      // turning round (a bicycle cannot reverse), as it does where the log ends.
      if (static_cast<std::size_t>(k) < input.expert_future.size() && input.expert_future[static_cast<std::size_t>(k)].y() > 0.0) {
        const Eigen::Vector3d& f = input.expert_future[static_cast<std::size_t>(k)];
        const double dx = f.y() - x, dy = f.z() - y, step = std::hypot(dx, dy);
        if (step > 1e-3) yaw = std::atan2(dy, dx);
        v = step / p_.dt;
        x = f.y(), y = f.z();
      } else {
        v = 0.0;
      }
      plan.trajectory.points.push_back({t, x, y, yaw, v});
    }
    plan.selected = plan.trajectory;
    return plan;
  }

 private:
  BaselineParams p_;
};

template <class Params>
Params readParams(const YAML::Node& node, const std::string& source) {
  Params p;
  if (node && !node.IsNull()) readYaml(node, source, p);
  return p;
}

// What the schema cannot see: each cost term's own parameters (a misspelled one names the file and
// the line of its entry) and the normalization's terms. Both are the user's errors.
void checkSamplingParams(const SamplingPlannerParams& p, const YAML::Node& node, const std::string& source) {
  const YAML::Node& root = node;  // const: lookups must not insert keys
  const YAML::Node costs = root && root.IsMap() ? root["costs"] : YAML::Node();
  for (std::size_t i = 0; i < p.costs.size(); ++i) {
    try {
      makeCostTerm(p.costs[i]);
    } catch (const std::invalid_argument& e) {
      YAML::Node at = root;
      if (costs && costs.IsSequence() && i < costs.size()) {
        const YAML::Node entry = costs[i];
        at = entry.IsMap() && entry["params"] ? entry["params"] : entry;
      }
      throw ConfigError(yaml_detail::where(source, at) + "costs[" + std::to_string(i) + "]: " + e.what());
    }
  }
  for (const auto& t : p.normalization.terms) {
    if (std::none_of(p.costs.begin(), p.costs.end(), [&](const auto& s) { return s.name == t; })) {
      const YAML::Node at = root && root.IsMap() && root["normalization"] ? root["normalization"] : root;
      throw ConfigError(yaml_detail::where(source, at) + "normalization.terms names '" + t +
                        "', not a configured cost term");
    }
  }
  if (const std::string why = pruningProblem(p); !why.empty()) {
    throw ConfigError(yaml_detail::where(source, root && root.IsMap() && root["pruning"] ? root["pruning"] : root) + why);
  }
}

SamplingPlannerParams readSamplingParams(const YAML::Node& node, const std::string& source, SamplingPlannerParams p = {}) {
  if (node && !node.IsNull()) readYaml(node, source, p);
  checkSamplingParams(p, node, source);
  return p;
}

}  // namespace

Registry<PlannerFactory>& plannerRegistry() {
  static Registry<PlannerFactory> registry("planner");
  return registry;
}

void registerBuiltinPlanners() {
  auto& r = plannerRegistry();
  r.add("sampling", [](const YAML::Node& n, const std::string& src) {
    return std::make_unique<SamplingPlanner>(readSamplingParams(n, src));
  });
  r.add("ompl_curves", [](const YAML::Node& n, const std::string& src) {
    SamplingPlannerParams defaults;
    defaults.sampler.name = "ompl_curves";
    const SamplingPlannerParams p = readSamplingParams(n, src, defaults);
    if (p.sampler.name != "ompl_curves") {
      throw ConfigError(src + ": planner 'ompl_curves' uses sampler 'ompl_curves', not '" + p.sampler.name + "'");
    }
    return std::make_unique<SamplingPlanner>(p);
  });
  r.add("constant_velocity", [](const YAML::Node& n, const std::string& src) {
    return std::make_unique<ConstantVelocityPlanner>(readParams<BaselineParams>(n, src));
  });
  r.add("stop", [](const YAML::Node& n, const std::string& src) {
    return std::make_unique<StopPlanner>(readParams<BaselineParams>(n, src));
  });
  r.add("log_future", [](const YAML::Node& n, const std::string& src) {
    return std::make_unique<LogFuturePlanner>(readParams<BaselineParams>(n, src));
  });
  r.add("pdm_closed", [](const YAML::Node& n, const std::string& src) {
    return std::make_unique<PdmPlanner>(readParams<PdmParams>(n, src));
  });
}

std::unique_ptr<Planner> makePlanner(const std::string& name, const YAML::Node& params, const std::string& source) {
  registerBuiltinPlanners();
  const auto& factory = plannerRegistry().get(name);
  try {
    return factory(params, source);
  } catch (const std::invalid_argument& e) {
    // A part's own check (a sampler's size, a planner's parameter pair): named by the config file.
    throw ConfigError(source + ": " + e.what());
  }
}

}  // namespace occloop
