// The sampling planner's branch and bound (PruningSpec): the same argmin and total as scoring every
// candidate, on random streets, with fewer candidates scored in full.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/config/yaml_config.hpp"
#include "planning/planners/planner.hpp"
#include "planning/planners/planner_config.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

// A random street: a road along a random heading with dividers, obstacle blobs that move along x
// over the stack's layers, a route along the right lane and a previous plan beside it.
PlanningInput randomStreet(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  PlanningInput in;
  in.bev = BevLayers::empty();
  const BevGridSpec& g = in.bev.grid;
  const double heading = (u(rng) - 0.5) * 0.3, half_width = 4.0 + 3.0 * u(rng);
  std::vector<std::array<double, 4>> blobs;  // x, y, radius, speed
  const int count = static_cast<int>(12 * u(rng));
  for (int b = 0; b < count; ++b) blobs.push_back({60 * u(rng) - 10, 16 * u(rng) - 8, 0.5 + 2 * u(rng), 8 * u(rng)});
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      const Eigen::Vector2d c = g.centerOf(i, j);
      const double across = -std::sin(heading) * c.x() + std::cos(heading) * c.y();
      const std::int64_t cell = g.flatIndex(i, j);
      in.bev.drivable[cell] = std::abs(across) < half_width ? 1.f : 0.f;
      in.bev.lane_divider[cell] = std::abs(std::abs(across) - half_width) < 0.3 || std::abs(across) < 0.2 ? 1.f : 0.f;
      for (int k = 0; k < in.bev.steps; ++k) {
        for (const auto& b : blobs) {
          if (std::hypot(c.x() - b[0] - b[3] * k * in.bev.dt, c.y() - b[1]) < b[2]) in.bev.obstacleLayer(k)[cell] = 1.f;
        }
      }
    }
  }
  const double lane = -half_width / 2;
  for (double s = -5; s <= 80; s += 2) {
    in.route_centreline.push_back({s * std::cos(heading) - lane * std::sin(heading), s * std::sin(heading) + lane * std::cos(heading)});
  }
  in.ego.speed = 12 * u(rng);
  in.ego.acceleration = 2 * u(rng) - 1;
  for (int k = 1; k <= 6; ++k) in.previous_plan.push_back({0.5 * k, in.ego.speed * 0.5 * k, lane + 0.5 * (u(rng) - 0.5)});
  const Command commands[] = {Command::Forward, Command::Left, Command::Right};
  in.command = commands[rng() % 3];
  return in;
}

SamplingPlannerParams laneKeeping() {
  const PlannerConfig config =
      loadPlannerConfig(testing::projectRoot() / "configs/planners/stp3_lanekeeping.yaml");
  SamplingPlannerParams p;
  readYaml(config.params, config.source, p);
  return p;
}

// Plans `trials` random streets with `pruned` and with the same params scoring every candidate:
// the same choice and total bit for bit, the same values for every scored candidate, and no pruned
// candidate whose bound reaches the chosen total. Returns in how many streets fewer candidates than
// the allowed ones were scored.
int expectTheSamePlans(const SamplingPlannerParams& pruned, int trials) {
  SamplingPlannerParams full = pruned;
  full.pruning.terms.clear();
  const SamplingPlanner with(pruned), without(full);
  std::mt19937 rng(7);
  int fewer = 0;
  for (int trial = 0; trial < trials; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const PlanningInput in = randomStreet(rng);
    const Plan a = with.plan(in), b = without.plan(in);
    EXPECT_EQ(a.chosen, b.chosen);
    if (a.chosen != b.chosen) continue;
    EXPECT_EQ(a.costs.total[a.chosen], b.costs.total[b.chosen]);
    EXPECT_EQ(b.costs.scored, b.candidates.size());
    EXPECT_LE(a.costs.scored, static_cast<int>(a.allowed.size()));
    fewer += a.costs.scored < static_cast<int>(a.allowed.size());
    // Every scored candidate has the values a full scoring gives it; the others' total is NaN.
    int scored = 0;
    for (int i = 0; i < a.candidates.size(); ++i) {
      if (std::isnan(a.costs.total[i])) continue;
      ++scored;
      EXPECT_EQ(a.costs.total[i], b.costs.total[i]) << "candidate " << i;
      for (std::size_t t = 0; t < a.costs.terms.size(); ++t) EXPECT_EQ(a.costs.values[t][i], b.costs.values[t][i]);
    }
    EXPECT_EQ(scored, a.costs.scored);
    // No pruned candidate could have won: its bound (the unpruned terms) is above the chosen total.
    for (int i : a.allowed) {
      if (!std::isnan(a.costs.total[i])) continue;
      float bound = 0;
      for (std::size_t t = 0; t < a.costs.terms.size(); ++t) {
        if (!std::isnan(a.costs.values[t][i])) bound += a.costs.values[t][i];
      }
      EXPECT_GT(bound, a.costs.total[a.chosen]) << "candidate " << i;
    }
  }
  return fewer;
}

TEST(Pruning, ChoosesWhatScoringEveryCandidateChoosesBitForBit) {
  const SamplingPlannerParams pruned = laneKeeping();
  ASSERT_FALSE(pruned.pruning.terms.empty()) << "stp3_lanekeeping.yaml prunes";
  const int trials = 24;
  EXPECT_GE(expectTheSamePlans(pruned, trials), trials / 2) << "pruning scored every allowed candidate in most trials";
}

// A normalization that scales a term over the candidates (here max, on an unpruned term) sees all
// of them, as without pruning.
TEST(Pruning, ANormalizedTermIsScaledOverEveryCandidate) {
  SamplingPlannerParams pruned = laneKeeping();
  pruned.normalization = {"max", {"route_tracking", "consistency"}};
  expectTheSamePlans(pruned, 12);
}

TEST(Pruning, RefusesTermsThatCannotBoundTheTotal) {
  SamplingPlannerParams p = laneKeeping();
  p.pruning.terms = {"progress"};  // -max forward distance: negative
  try {
    SamplingPlanner{p};
    FAIL() << "pruning by progress accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'progress', which can be negative"), std::string::npos) << e.what();
  }
  p.pruning.terms = {"headway", "box_collision"};  // not configured
  EXPECT_THROW(SamplingPlanner{p}, std::invalid_argument);
  p.pruning.terms = {"safety"};
  p.costs[0].weight = -1;  // a negative weight (the YAML's domain refuses it; code can set it)
  ASSERT_EQ(p.costs[0].name, "safety");
  EXPECT_THROW(SamplingPlanner{p}, std::invalid_argument);
  p = laneKeeping();
  p.normalization = {"max", {"safety"}};
  p.pruning.terms = {"safety"};
  try {
    SamplingPlanner{p};
    FAIL() << "pruning a normalized term accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("normalization 'max'"), std::string::npos) << e.what();
  }
  p.pruning.terms = {"headway"};  // unnormalized: fine beside a normalized safety
  EXPECT_NO_THROW(SamplingPlanner{p});
  // From a file, the error names the file and the line of `pruning`.
  try {
    makePlanner(plannerConfigFromYaml(YAML::Load("planner: sampling\nparams:\n  costs: [{name: progress}]\n"
                                                 "  normalization: {terms: []}\n  pruning: {terms: [progress]}\n"),
                                      "planner.yaml"));
    FAIL() << "pruning by progress accepted from a file";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.yaml:5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace occloop
