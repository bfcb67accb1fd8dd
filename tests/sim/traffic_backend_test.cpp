// The closed loop's parts in nuPlan's shape: traffic backends named in YAML are checked against
// their registry, a backend that cannot run on a scenario says why, and step observers see every
// replan and every step of an episode.

#include "sim/closedloop/closed_loop_runner.hpp"
#include "sim/closedloop/traffic_backend.hpp"

#include <gtest/gtest.h>

#include "core/config/yaml_config.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

TEST(TrafficBackend, ANameTheRegistryLacksIsALoadErrorListingItsNames) {
  OCCLOOP_EXPECT_THROW_WITH(loadYamlString<ClosedLoopParams>("replan_rate_hz: 2\ntraffic: sumo_magic\n", "p.yaml"), ConfigError,
                            "p.yaml:2", "traffic", "sumo_magic", "sumo_reactive", "sumo_replay");
  EXPECT_EQ(loadYamlString<ClosedLoopParams>("traffic: sumo_replay\n").traffic, "sumo_replay");
  EXPECT_EQ(ClosedLoopParams{}.traffic, "scenario");
}

TEST(TrafficBackend, TheScenarioModeNamesABackendUnlessTheExperimentDoes) {
  ScenarioConfig c;
  c.mode = "reactive";
  EXPECT_EQ(trafficBackendFor(c, "scenario"), "sumo_reactive");
  c.mode = "non_reactive";
  EXPECT_EQ(trafficBackendFor(c, "scenario"), "sumo_replay");
  EXPECT_EQ(trafficBackendFor(c, "sumo_reactive"), "sumo_reactive");
  OCCLOOP_EXPECT_THROW_WITH(makeTrafficBackend("nope", {}), std::invalid_argument, "traffic backend", "nope", "sumo_reactive");
}

BuiltScenario straightRoad(const testing::TempDir& dir) {
  testing::writeText(dir / "straight.yaml",
                     "name: straight\nseed: 4\nduration: 3\n"
                     "net: {generate: {kind: grid, grid_number: 2, grid_length: 150, lanes: 1, sidewalks: false, crossings: false}}\n"
                     "world: {construction_zones_per_km: 0, walkers_per_km: 0}\n"
                     "actors: [{id: lead, type: car, edge: A0B0, lane: 0, position: 60, speed: 6}]\n"
                     "ego: {route: [A0B0], position: 20, speed: 6}\n");
  return buildScenario(loadScenario(dir / "straight.yaml"), dir / "straight.yaml", dir / "work");
}

PlanningStack stp3OnBoxes() {
  PipelineConfig p;
  p.planner = (testing::projectRoot() / "configs/planners/stp3_closedloop.yaml").string();
  return PlanningStack(p);
}

TEST(TrafficBackend, ReplayWithoutTheExpertsTrafficSaysWhy) {
  testing::TempDir dir;
  const BuiltScenario s = straightRoad(dir);
  ClosedLoopParams params;
  params.traffic = "sumo_replay";
  OCCLOOP_EXPECT_THROW_WITH(runEpisode(s, stp3OnBoxes(), params, ScoringConfig{}, ExpertRun{s.route_length, {}}),
                            std::invalid_argument, "straight", "sumo_replay", "expert's recorded traffic");
}

// Counts what it is told, and checks the loop tells it in order.
class CountingObserver : public StepObserver {
 public:
  void onReplan(const ReplanEvent& e) override {
    ++replans;
    EXPECT_FALSE(e.reference.points.empty());
    EXPECT_LE(e.observed_t, e.t);
    EXPECT_GT(e.t + 1e-9, last_t) << "a replan comes before its step";
  }
  void onStep(const StepEvent& e) override {
    ++steps;
    EXPECT_GT(e.t, last_t);
    last_t = e.t;
    EXPECT_NEAR(e.ego.x, e.state.ego.x, 1e-12);
    actors_seen += static_cast<int>(e.shapes.size());
  }
  void onEnd(const EpisodeResult& r) override { ended_with = static_cast<int>(r.steps.size()); }
  int replans = 0, steps = 0, actors_seen = 0, ended_with = -1;
  double last_t = -1.0;
};

TEST(StepObservers, SeeEveryReplanAndStepAndTheEnd) {
  testing::TempDir dir;
  const BuiltScenario s = straightRoad(dir);
  ClosedLoopParams params;
  params.replan_rate_hz = 2.0;
  CountingObserver counting;
  const EpisodeResult r = runEpisode(s, stp3OnBoxes(), params, ScoringConfig{}, ExpertRun{s.route_length, {}}, {&counting});
  ASSERT_EQ(r.steps.size(), 30u);
  EXPECT_EQ(counting.steps, 30);
  EXPECT_EQ(counting.replans, 6);  // every fifth 0.1 s step of 3 s
  EXPECT_EQ(counting.ended_with, 30);
  EXPECT_GE(counting.actors_seen, 30) << "the lead car is in every step's traffic";
  EXPECT_GT(r.stage_ms.at("traffic"), 0.0);
}

}  // namespace
}  // namespace occloop
