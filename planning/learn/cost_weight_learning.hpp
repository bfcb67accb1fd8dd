#pragma once
// Learning cost-term weights from demonstrations with ST-P3's max-margin objective: the expert's
// cost must be lower than every candidate's by a margin that grows with the candidate's distance
// from the expert,
//   min_w  sum_examples mean_candidates softplus_beta(w . (f_expert - f_c) + m * d(c, expert)) + l2 |w|^2
// with w >= 0 (a smooth hinge, solved with Ceres). Features are the planner's per-term values
// after normalization and before weighting (SamplingPlanner::termFeatures).

#include <string>
#include <vector>

#include "core/config/domain.hpp"
#include "planning/core/trajectory.hpp"
#include "planning/planners/planner.hpp"

namespace occloop {

struct WeightLearningExample {
  std::vector<float> expert;                  // [term]
  std::vector<std::vector<float>> candidates;  // [candidate][term]
  std::vector<float> distance;                 // [candidate] mean L2 distance to the expert (m)
};

struct WeightLearningParams {
  double margin_per_metre = 0.05;
  double l2 = 1e-4;
  double softplus_beta = 20.0;  // sharpness of the smooth hinge
  int max_iterations = 200;
  std::vector<std::string> fixed_terms;  // terms whose weight stays at its initial value
  template <class A>
  void visit(A& a) {
    a("margin_per_metre", margin_per_metre, Domain::nonNegative());
    a("l2", l2);
    a("softplus_beta", softplus_beta, Domain::positive());
    a("max_iterations", max_iterations, Domain::closed(1, 1000000));
    a("fixed_terms", fixed_terms);
  }
};

struct LearnedWeights {
  std::vector<std::string> terms;
  std::vector<double> weights;
  double initial_objective = 0;
  double final_objective = 0;
  // Fraction of examples whose expert beats every candidate under the learned weights.
  double expert_is_argmin = 0;
};

// One example from a planning input and its expert trajectory, with the planner's candidates.
WeightLearningExample makeWeightLearningExample(const SamplingPlanner& planner, const PlanningInput& input,
                                                const Trajectory& expert);

LearnedWeights learnCostWeights(const std::vector<WeightLearningExample>& examples,
                                const std::vector<std::string>& terms, const std::vector<double>& initial,
                                const WeightLearningParams& params = {});

}  // namespace occloop
