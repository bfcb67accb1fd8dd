#include "planning/gru/gru_refiner.hpp"

#include <gtest/gtest.h>

#include "core/math/random.hpp"
#include "planning/planners/planner.hpp"
#include "planning/planners/planner_config.hpp"
#include "core/config/yaml_config.hpp"
#include "planning/raster/rasterizer.hpp"
#include "tests/planning/planning_scenes.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

Trajectory line(double v, double y_per_step) {
  Trajectory t;
  for (int k = 0; k < 6; ++k) t.points.push_back({0.5 * (k + 1), v * 0.5 * (k + 1), y_per_step * (k + 1), 0, v});
  return t;
}

// A task the argmin cannot solve alone: the expert drifts left or right as the BEV says.
std::vector<GruSample> makeSamples(int n, const GruRefinerParams& params, std::uint64_t seed) {
  Random rng(seed);
  std::vector<GruSample> out;
  for (int i = 0; i < n; ++i) {
    SceneEstimate scene;
    const bool obstacle_left = rng.bernoulli(0.5);
    scene.boxes = {testing::carBox(10, obstacle_left ? 3.0 : -3.0)};
    PlanningInput in;
    in.bev = makeRasterizer("boxes")->rasterize(scene, BevGridSpec::stp3());
    const double v = rng.uniform(3, 8);
    out.push_back(makeGruSample(in, line(v, 0.0), line(v, obstacle_left ? -0.3 : 0.3), params));
  }
  return out;
}

TEST(GruRefiner, ShapesAndTheUntrainedOutputStaysNearTheSelection) {
  torch::manual_seed(0);
  GruRefinerParams p;
  GruRefinerNet net(p);
  const auto samples = makeSamples(2, p, 1);
  EXPECT_EQ(samples[0].feature.sizes(), (std::vector<std::int64_t>{9, 50, 50}));
  const torch::Tensor out = net->forward(torch::stack({samples[0].feature, samples[1].feature}),
                                         torch::zeros({2, 6, 2}), torch::zeros({2, 2}));
  EXPECT_EQ(out.sizes(), (std::vector<std::int64_t>{2, 6, 2}));
  EXPECT_LT(out.abs().max().item<float>(), 10.0f);
}

TEST(GruRefiner, TrainingLowersTheValidationLossAndCheckpointsRoundTrip) {
  torch::set_num_threads(1);
  GruRefinerParams p;
  GruTrainerParams t;
  t.learning_rate = 1e-3;
  t.batch_size = 8;
  t.seed = 3;
  GruTrainer trainer(p, t);
  const auto train = makeSamples(64, p, 10), val = makeSamples(16, p, 20);
  const double before = trainer.evaluate(val);
  for (int e = 0; e < 15; ++e) trainer.epoch(train);
  const double after = trainer.evaluate(val);
  EXPECT_LT(after, 0.3 * before) << before << " -> " << after;

  testing::TempDir dir;
  trainer.save(dir / "gru.pt");
  GruRefinerNet loaded = loadGruCheckpoint(dir / "gru.pt");
  torch::NoGradGuard no_grad;
  trainer.net()->eval();
  const auto f = val[0].feature.unsqueeze(0);
  const auto sel = torch::zeros({1, 6, 2}), tgt = torch::zeros({1, 2});
  EXPECT_TRUE(torch::allclose(trainer.net()->forward(f, sel, tgt), loaded->forward(f, sel, tgt)));

  // The registered refiner runs inside the sampling planner and moves the plan away from the car.
  registerGruRefiner();
  const auto planner =
      makePlanner("sampling", YAML::Load("refiner: {name: gru, checkpoint: " + (dir / "gru.pt").string() + "}"), "t");
  SceneEstimate scene;
  scene.boxes = {testing::carBox(10, 3.0)};
  PlanningInput in;
  in.ego.speed = 5;
  in.bev = makeRasterizer("boxes")->rasterize(scene, BevGridSpec::stp3());
  const Plan plan = planner->plan(in);
  ASSERT_EQ(plan.trajectory.size(), 6u);
  EXPECT_TRUE(plan.trajectory.allFinite());
  EXPECT_LT(plan.trajectory.points.back().y - plan.selected.points.back().y, 0.0);  // drifts right, away
}

TEST(GruRefiner, MissingCheckpointIsAClearError) {
  registerGruRefiner();
  RefinerSpec spec;
  spec.name = "gru";
  EXPECT_THROW(makeRefiner(spec), std::invalid_argument);
  spec.checkpoint = "/nonexistent/gru.pt";
  try {
    makeRefiner(spec);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/gru.pt"), std::string::npos);
  }
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

// The shipped GRU planner config plans once its checkpoint exists.
// Every shipped GRU planner (one per representation) plans once a checkpoint is there.
TEST(GruRefiner, TheShippedGruPlannerConfigsPlanWithACheckpoint) {
  testing::TempDir dir;
  GruRefinerNet net(GruRefinerParams{});
  saveGruCheckpoint(net, dir / "gru.pt");
  registerGruRefiner();
  for (const char* name : {"stp3_gru.yaml", "stp3_gru_occupancy.yaml", "stp3_gru_occupancy_full.yaml", "stp3_gru_segmentation.yaml"}) {
    const auto file = testing::projectRoot() / "configs" / "planners" / name;
    YAML::Node node = YAML::Clone(loadPlannerYaml(file));
    EXPECT_EQ(node["params"]["refiner"]["name"].as<std::string>(), "gru") << name;
    node["params"]["refiner"]["checkpoint"] = (dir / "gru.pt").string();
    const auto planner = makePlanner(plannerConfigFromYaml(node, file.string()));
    PlanningInput in;
    in.ego.speed = 5;
    in.bev = makeRasterizer("boxes")->rasterize(SceneEstimate{}, BevGridSpec::stp3());
    const Plan plan = planner->plan(in);
    EXPECT_EQ(plan.trajectory.size(), 6u) << name;
    EXPECT_TRUE(plan.trajectory.allFinite()) << name;
  }
}

}  // namespace
}  // namespace occloop
