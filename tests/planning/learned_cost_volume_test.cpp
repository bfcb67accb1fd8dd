#include "planning/gru/learned_cost_volume.hpp"

#include <gtest/gtest.h>

#include "core/config/yaml_config.hpp"
#include "core/math/random.hpp"
#include "planning/planners/planner.hpp"
#include "planning/raster/rasterizer.hpp"
#include "tests/planning/planning_scenes.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

CostVolume coarseVolume(float value) {
  CostVolume v;
  v.downsample = 4;
  v.steps = 6;
  v.values.assign(static_cast<std::size_t>(6) * 50 * 50, value);
  return v;
}

TEST(CostVolume, CellsFollowSt3psTruncateAndClipRule) {
  const CostVolume v = coarseVolume(0);
  EXPECT_EQ(v.cellOf(-50.0, -50.0), 0);
  EXPECT_EQ(v.cellOf(-48.01, -50.0), 0);     // 1.995 cells of 2 m: truncated
  EXPECT_EQ(v.cellOf(-47.99, -50.0), 1);
  EXPECT_EQ(v.cellOf(0.0, 0.0), 25 * 50 + 25);
  EXPECT_EQ(v.cellOf(0.0, 1.99), 25 * 50 + 25);  // rows run along y
  EXPECT_EQ(v.cellOf(0.0, 2.01), 26 * 50 + 25);
  EXPECT_EQ(v.cellOf(60.0, 0.0), 25 * 50 + 49);  // off the grid: the border cell, not dropped
  EXPECT_EQ(v.cellOf(-70.0, -70.0), 0);
  CostVolume bad = v;
  bad.values.pop_back();
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = v;
  bad.downsample = 3;  // 200 is not divisible by 3
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// A model that predicts a fixed volume: high cost beyond x_wall at every step.
class WallVolumeModel : public CostVolumeModel {
 public:
  explicit WallVolumeModel(double x_wall) : x_wall_(x_wall) {}
  std::string name() const override { return "wall_test"; }
  CostVolume predict(const PlanningInput& input) const override {
    CostVolume v = coarseVolume(0);
    v.grid = input.bev.grid;
    for (int k = 0; k < v.steps; ++k) {
      for (int r = 0; r < v.rows(); ++r) {
        for (int c = 0; c < v.cols(); ++c) {
          const double x = v.grid.min_x + (c + 0.5) * v.grid.resolution * v.downsample;
          if (x > x_wall_) v.values[(static_cast<std::size_t>(k) * v.rows() + r) * v.cols() + c] = 5.0f;
        }
      }
    }
    return v;
  }

 private:
  double x_wall_;
};

PlanningInput emptyInput(double speed) {
  PlanningInput in;
  in.ego.speed = speed;
  in.bev = makeRasterizer("boxes")->rasterize(SceneEstimate{}, BevGridSpec::stp3());
  return in;
}

const char* kVolumePlanner =
    "cost_volume: {name: wall_test}\n"
    "costs:\n"
    "  - {name: safety, weight: 1}\n  - {name: comfort, weight: 0.1}\n  - {name: progress, weight: 0.5}\n"
    "  - {name: learned_volume, weight: 1, params: {factor: 100}}\n";

TEST(LearnedVolumeTerm, AVolumeOfHighCostAheadSlowsThePlanAndNeedsItsModel) {
  registerBuiltinPlanners();
  costVolumeModelRegistry().add("wall_test", [](const CostVolumeSpec&) { return std::make_unique<WallVolumeModel>(12.0); });
  const PlanningInput in = emptyInput(8.0);
  const auto free = makePlanner("sampling", YAML::Load("costs: [{name: safety}, {name: comfort, weight: 0.1}, "
                                                       "{name: progress, weight: 0.5}]"), "t");
  const auto walled = makePlanner("sampling", YAML::Load(kVolumePlanner), "t");
  const Plan a = free->plan(in), b = walled->plan(in);
  EXPECT_GT(a.selected.points.back().x, 14.0);
  EXPECT_LT(b.selected.points.back().x, 12.0 + 2.0);  // stays before the wall's first cell
  EXPECT_TRUE(b.timings_ms.count("cost_volume"));
  // Per pose: clamp(100 * 5, 0, 100) = 100 for a pose beyond the wall.
  const auto& terms = b.costs.terms;
  const auto t = std::find(terms.begin(), terms.end(), "learned_volume") - terms.begin();
  ASSERT_LT(t, static_cast<long>(terms.size()));
  const float far = b.costs.values[t][std::max_element(b.costs.values[t].begin(), b.costs.values[t].end()) -
                                      b.costs.values[t].begin()];
  EXPECT_FLOAT_EQ(far, 500.f);  // the first pose (0.5 s) never reaches 12 m: five poses beyond

  // The term without a model, and a model without the term, are errors.
  EXPECT_THROW(makePlanner("sampling", YAML::Load("costs: [{name: safety}, {name: learned_volume}]"), "t"),
               ConfigError);
  EXPECT_THROW(makePlanner("sampling", YAML::Load("cost_volume: {name: wall_test}"), "t"), ConfigError);
}

// The expert drives slowly (v = 2 m/s) where the argmin goes fast (about 40 m in 3 s): both losses
// fall, and with the hinge the argmin comes closer to the expert.
struct SlowExpertSet {
  std::vector<CostVolumeExample> examples;
  std::vector<double> speed;
  std::vector<Trajectory> argmin, expert;
};
SlowExpertSet slowExpertExamples(int n, const SamplingPlanner& planner, const LearnedCostVolumeParams& p, std::uint64_t seed) {
  Random rng(seed);
  SlowExpertSet out;
  for (int i = 0; i < n; ++i) {
    out.speed.push_back(rng.uniform(2, 6));
    const PlanningInput in = emptyInput(out.speed.back());
    const Trajectory slow = rollOut(2.0, 0.0, 0.0, 6, 0.5);
    const Plan plan = planner.plan(in);
    out.examples.push_back(makeCostVolumeExample(planner, in, plan, slow, p));
    out.argmin.push_back(plan.selected);
    out.expert.push_back(slow);
  }
  return out;
}

double meanFinalError(const std::vector<Trajectory>& a, const std::vector<Trajectory>& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += std::abs(a[i].points.back().x - b[i].points.back().x);
  return sum / a.size();
}

TEST(LearnedCostVolume, MaxMarginTrainingMovesTheArgminTowardsTheExpertAndRoundTrips) {
  torch::set_num_threads(1);
  SamplingPlanner planner(SamplingPlannerParams{});
  LearnedCostVolumeParams p;
  const SlowExpertSet train = slowExpertExamples(24, planner, p, 1), val = slowExpertExamples(8, planner, p, 2);
  ASSERT_EQ(val.examples[0].input.sizes(), (std::vector<std::int64_t>{12, 50, 50}));
  ASSERT_EQ(val.examples[0].cells.size(0), val.examples[0].candidates.size());
  registerLearnedCostVolume();
  for (const std::string loss : {"stp3", "hinge"}) {
    CostVolumeTrainerParams t;
    t.loss = loss;
    t.learning_rate = 3e-3;
    t.batch_size = 8;
    CostVolumeTrainer trainer(p, t);
    const double before = trainer.evaluate(val.examples);
    for (int e = 0; e < 8; ++e) trainer.epoch(train.examples);
    EXPECT_LT(trainer.evaluate(val.examples), before) << loss;
    const std::vector<Trajectory> chosen = trainer.select(val.examples);
    // The hinge keeps raising the fast candidates' cost above the expert's; ST-P3's loss stops once
    // a candidate's volume reaches the expert's (its inner relu), so only the hinge moves the argmin.
    if (loss == "hinge") {
      EXPECT_LT(meanFinalError(chosen, val.expert), 0.8 * meanFinalError(val.argmin, val.expert));
    }
    // The registered model inside the planner picks what the trainer's argmin picks.
    testing::TempDir dir;
    trainer.save(dir / "cost_volume.pt");
    const auto trained = makePlanner(
        "sampling",
        YAML::Load("cost_volume: {name: learned, checkpoint: " + (dir / "cost_volume.pt").string() + "}\n" +
                   "costs: [{name: safety}, {name: headway}, {name: drivable, weight: 5}, {name: lane_divider}, "
                   "{name: comfort, weight: 0.1}, {name: progress, weight: 0.5}, {name: learned_volume}]"),
        "t");
    for (std::size_t i = 0; i < 3; ++i) {
      const Plan plan = trained->plan(emptyInput(val.speed[i]));
      EXPECT_NEAR(plan.selected.points.back().x, chosen[i].points.back().x, 1e-4) << loss << " " << i;
      EXPECT_NEAR(plan.selected.points.back().y, chosen[i].points.back().y, 1e-4) << loss << " " << i;
    }
  }
}

TEST(LearnedCostVolume, MissingCheckpointIsAClearError) {
  registerLearnedCostVolume();
  CostVolumeSpec spec;
  spec.name = "learned";
  EXPECT_THROW(makeCostVolumeModel(spec), std::invalid_argument);
  spec.checkpoint = "/nonexistent/cost_volume.pt";
  try {
    makeCostVolumeModel(spec);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/cost_volume.pt"), std::string::npos);
  }
}

}  // namespace
}  // namespace occloop
