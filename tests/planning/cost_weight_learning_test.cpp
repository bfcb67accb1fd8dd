#include "planning/learn/cost_weight_learning.hpp"

#include <gtest/gtest.h>

#include "core/math/random.hpp"
#include "tests/planning/planning_scenes.hpp"

namespace occloop {
namespace {

PlanningInput randomScene(Random& rng) {
  SceneEstimate scene;
  for (int k = 0; k < 3; ++k) {
    scene.boxes.push_back(testing::carBox(rng.uniform(6, 35), rng.uniform(-4, 4), rng.uniform(-0.3, 0.3)));
  }
  PlanningInput in;
  in.ego.speed = rng.uniform(2, 12);
  in.bev = makeRasterizer("boxes")->rasterize(scene, BevGridSpec::stp3());
  return in;
}

// Weights learned from the choices of a planner with hand-set weights come back within 40% of
// them (the scale is fixed by holding progress at its true 0.5), and reproduce its choices.
TEST(CostWeightLearning, RecoversHandSetWeightsFromAPlannersChoices) {
  SamplingPlannerParams truth;
  truth.costs = {{"safety", 1.0, 100, {}}, {"comfort", 0.1, 100, {}}, {"progress", 0.5, 100, {}}};
  truth.sampler.stp3.num_samples = 600;
  const SamplingPlanner expert(truth);
  SamplingPlannerParams start = truth;
  for (auto& c : start.costs) c.weight = 1.0;
  const SamplingPlanner learner(start);

  Random rng(5);
  std::vector<WeightLearningExample> train, held_out;
  for (int i = 0; i < 80; ++i) {
    const PlanningInput in = randomScene(rng);
    (i < 60 ? train : held_out).push_back(makeWeightLearningExample(learner, in, expert.plan(in).selected));
  }
  WeightLearningParams p;
  p.fixed_terms = {"progress"};
  const LearnedWeights w = learnCostWeights(train, learner.termNames(), {1.0, 1.0, 0.5}, p);
  ASSERT_EQ(w.terms, (std::vector<std::string>{"safety", "comfort", "progress"}));
  EXPECT_LT(w.final_objective, 0.01 * w.initial_objective);
  EXPECT_NEAR(w.weights[0], 1.0, 0.4);
  EXPECT_NEAR(w.weights[1], 0.1, 0.04);
  EXPECT_DOUBLE_EQ(w.weights[2], 0.5);
  EXPECT_GE(w.expert_is_argmin, 0.95);
  // On scenes it has not seen, the learned weights pick what the hand-set ones pick.
  const LearnedWeights check = learnCostWeights(held_out, w.terms, w.weights, [] {
    WeightLearningParams none;
    none.max_iterations = 0;
    return none;
  }());
  EXPECT_GE(check.expert_is_argmin, 0.9);
  // The initial all-ones weights do not reproduce the expert's choices as well.
  WeightLearningParams none;
  none.max_iterations = 0;
  EXPECT_LT(learnCostWeights(held_out, w.terms, {1.0, 1.0, 0.5}, none).expert_is_argmin, check.expert_is_argmin);
}

TEST(CostWeightLearning, RejectsMismatchedInputs) {
  WeightLearningExample e;
  e.expert = {1.f, 2.f};
  EXPECT_THROW(learnCostWeights({e}, {"a", "b"}, {1.0}), std::invalid_argument);
  EXPECT_THROW(learnCostWeights({e}, {"a", "b", "c"}, {1.0, 1.0, 1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace occloop
