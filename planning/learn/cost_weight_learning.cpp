#include "planning/learn/cost_weight_learning.hpp"

#include <ceres/ceres.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

namespace occloop {

WeightLearningExample makeWeightLearningExample(const SamplingPlanner& planner, const PlanningInput& input,
                                                const Trajectory& expert) {
  input.validate();
  Plan plan = planner.plan(input);
  CandidateSet all = plan.candidates;
  all.append(expert, static_cast<float>(input.ego.speed));  // the expert is normalized with the candidates
  CostContext ctx(input, planner.params().footprint);
  const auto f = planner.termFeatures(ctx, all);
  const int n = plan.candidates.size();
  WeightLearningExample ex;
  for (const auto& term : f) ex.expert.push_back(term[n]);
  // Only the candidates the command allows compete with the expert (as in the planner's argmin).
  for (int c : plan.allowed) {
    std::vector<float> values;
    for (const auto& term : f) values.push_back(term[c]);
    ex.candidates.push_back(std::move(values));
    double d = 0;
    for (int k = 0; k < all.steps; ++k) {
      const int q = all.index(c, k);
      d += std::hypot(all.x[q] - expert.points[k].x, all.y[q] - expert.points[k].y);
    }
    ex.distance.push_back(static_cast<float>(d / all.steps));
  }
  return ex;
}

namespace {

// sqrt(2 softplus(w . (f_e - f_c) + margin)) / sqrt(N): half its square is the smooth hinge.
struct HingeResidual {
  HingeResidual(std::vector<double> diff, double margin, double beta, double scale)
      : diff_(std::move(diff)), margin_(margin), beta_(beta), scale_(scale) {}
  template <class T>
  bool operator()(T const* const* params, T* r) const {
    const T* w = params[0];
    T z = T(margin_);
    for (std::size_t i = 0; i < diff_.size(); ++i) z += w[i] * diff_[i];
    using std::exp;
    using std::log;
    using std::sqrt;
    const T bz = T(beta_) * z;
    // softplus(bz) / beta, written to stay finite for large |bz|.
    const T sp = (bz > T(30.0) ? bz : log(T(1.0) + exp(bz))) / T(beta_);
    r[0] = sqrt(T(2.0) * sp + T(1e-12)) * T(scale_);
    return true;
  }
  std::vector<double> diff_;
  double margin_, beta_, scale_;
};

struct L2Residual {
  L2Residual(int n, double weight) : n_(n), w_(std::sqrt(2 * weight)) {}
  template <class T>
  bool operator()(T const* const* params, T* r) const {
    for (int i = 0; i < n_; ++i) r[i] = T(w_) * params[0][i];
    return true;
  }
  int n_;
  double w_;
};

double objective(const std::vector<WeightLearningExample>& ex, const std::vector<double>& w, const WeightLearningParams& p,
                 double* argmin_fraction) {
  double total = 0;
  int wins = 0;
  for (const auto& e : ex) {
    double expert = 0;
    for (std::size_t t = 0; t < w.size(); ++t) expert += w[t] * e.expert[t];
    double sum = 0;
    bool win = true;
    for (std::size_t c = 0; c < e.candidates.size(); ++c) {
      double cost = 0;
      for (std::size_t t = 0; t < w.size(); ++t) cost += w[t] * e.candidates[c][t];
      const double z = p.softplus_beta * (expert - cost + p.margin_per_metre * e.distance[c]);
      sum += (z > 30 ? z : std::log1p(std::exp(z))) / p.softplus_beta;
      if (cost < expert - 1e-9 && e.distance[c] > 0.05) win = false;
    }
    total += e.candidates.empty() ? 0 : sum / e.candidates.size();
    wins += win;
  }
  double reg = 0;
  for (double x : w) reg += x * x;
  if (argmin_fraction) *argmin_fraction = ex.empty() ? 0 : double(wins) / ex.size();
  return total + p.l2 * reg;
}

}  // namespace

LearnedWeights learnCostWeights(const std::vector<WeightLearningExample>& examples, const std::vector<std::string>& terms,
                                const std::vector<double>& initial, const WeightLearningParams& p) {
  const int n = static_cast<int>(terms.size());
  if (static_cast<int>(initial.size()) != n) throw std::invalid_argument("learnCostWeights: one initial weight per term");
  for (const auto& e : examples) {
    if (static_cast<int>(e.expert.size()) != n) throw std::invalid_argument("learnCostWeights: example has another term count");
  }
  for (const auto& f : p.fixed_terms) {
    if (std::find(terms.begin(), terms.end(), f) == terms.end()) {
      throw std::invalid_argument(fmt::format("fixed_terms names '{}', not a cost term of the planner (its terms: {})", f,
                                              fmt::join(terms, ", ")));
    }
  }
  LearnedWeights out;
  out.terms = terms;
  std::vector<double> w = initial;
  out.initial_objective = objective(examples, w, p, nullptr);

  ceres::Problem problem;
  for (const auto& e : examples) {
    const double scale = e.candidates.empty() ? 0 : 1.0 / std::sqrt(double(e.candidates.size()));
    for (std::size_t c = 0; c < e.candidates.size(); ++c) {
      std::vector<double> diff(n);
      for (int t = 0; t < n; ++t) diff[t] = double(e.expert[t]) - double(e.candidates[c][t]);
      auto* cost = new ceres::DynamicAutoDiffCostFunction<HingeResidual, 8>(
          new HingeResidual(std::move(diff), p.margin_per_metre * e.distance[c], p.softplus_beta, scale));
      cost->AddParameterBlock(n);
      cost->SetNumResiduals(1);
      problem.AddResidualBlock(cost, nullptr, w.data());
    }
  }
  auto* reg = new ceres::DynamicAutoDiffCostFunction<L2Residual, 8>(new L2Residual(n, p.l2));
  reg->AddParameterBlock(n);
  reg->SetNumResiduals(n);
  problem.AddResidualBlock(reg, nullptr, w.data());
  for (int t = 0; t < n; ++t) problem.SetParameterLowerBound(w.data(), t, 0.0);
  std::vector<int> fixed;
  for (int t = 0; t < n; ++t) {
    if (std::find(p.fixed_terms.begin(), p.fixed_terms.end(), terms[t]) != p.fixed_terms.end()) fixed.push_back(t);
  }
  if (!fixed.empty()) problem.SetManifold(w.data(), new ceres::SubsetManifold(n, fixed));
  ceres::Solver::Options options;
  options.max_num_iterations = p.max_iterations;
  options.linear_solver_type = ceres::DENSE_QR;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  out.weights = w;
  out.final_objective = objective(examples, w, p, &out.expert_is_argmin);
  return out;
}

}  // namespace occloop
