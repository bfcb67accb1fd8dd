// The closed loop's parts in nuPlan's shape: traffic backends named in YAML are checked against
// their registry, a backend that cannot run on a scenario says why, and step observers see every
// replan and every step of an episode.

#include "sim/closedloop/closed_loop_experiment.hpp"
#include "sim/closedloop/closed_loop_runner.hpp"
#include "sim/closedloop/sumo_traffic.hpp"
#include "sim/closedloop/traffic_backend.hpp"

#include <gtest/gtest.h>

#include "core/config/yaml_config.hpp"
#include "tests/sim/short_scenario.hpp"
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


PlanningStack stp3OnBoxes() {
  PipelineConfig p;
  p.planner = (testing::projectRoot() / "configs/planners/stp3_closedloop.yaml").string();
  return PlanningStack(p);
}

TEST(TrafficBackend, ReplayWithoutTheExpertsTrafficSaysWhy) {
  testing::TempDir dir;
  const BuiltScenario s = testing::shortScenario(dir);
  ClosedLoopParams params;
  params.traffic = "sumo_replay";
  OCCLOOP_EXPECT_THROW_WITH(runEpisode(s, stp3OnBoxes(), params, ScoringConfig{}, ExpertRun{s.route_length, {}}),
                            std::invalid_argument, "short", "sumo_replay", "expert's recorded traffic");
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

// SUMO takes a vehicle that has waited longer than its time-to-teleport (300 s by default) off the
// road, the ego too: placed every step at a standstill on its one-edge route, it leaves the
// simulation at 300 s. With the closed loop's parameters it stays where it is put.
TEST(SumoTraffic, AnEgoStandingLongerThanSumosTeleportTimeStaysInTheSimulation) {
  testing::TempDir dir;
  const BuiltScenario s = testing::shortScenario(dir);
  const auto standsUntil = [&](const TrafficSimParams& p) {
    auto sim = TrafficSim::open(s.files, p);
    TrafficSim::VehicleSpawn ego{kEgoId, kEgoId, {"A0B0"}, sim->time(), 30.0, 0.0, 0};
    sim->addVehicle(ego);
    sim->step();
    const auto start = sim->actor(kEgoId);
    EXPECT_TRUE(start);
    if (!start) return 0.0;
    sim->setExternal(kEgoId);
    while (sim->time() < 330.0 && sim->actor(kEgoId)) {
      sim->moveVehicle(kEgoId, start->center.head<2>(), start->yaw, 0.0, /*keep_route=*/true);
      sim->step();
    }
    return sim->time();
  };
  TrafficSimParams sumo_default;
  sumo_default.step_length = 0.1;
  EXPECT_LT(standsUntil(sumo_default), 310.0);
  EXPECT_GE(standsUntil(closedLoopTrafficParams(4)), 330.0);
}

TEST(StepObservers, SeeEveryReplanAndStepAndTheEnd) {
  testing::TempDir dir;
  const BuiltScenario s = testing::shortScenario(dir);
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

TEST(ReplanningRate, IsTenHertzOverNAndNoLongerThanAPlan) {
  ClosedLoopParams p;
  EXPECT_EQ(replanEverySteps(p, Horizon{}), 1);
  p.replan_rate_hz = 2.0;
  EXPECT_EQ(replanEverySteps(p, Horizon{}), 5);
  p.replan_rate_hz = 3.0;  // every 3.33 steps: once rounded silently to 3.33 Hz
  OCCLOOP_EXPECT_THROW_WITH(replanEverySteps(p, Horizon{}), std::invalid_argument, "replan_rate_hz 3", "10 Hz / n");
  p.replan_rate_hz = 0.25;  // every 4 s, past a 3 s plan
  OCCLOOP_EXPECT_THROW_WITH(replanEverySteps(p, Horizon{}), std::invalid_argument, "every 4 s", "6 x 0.5 s = 3 s");
  EXPECT_EQ(replanEverySteps(p, Horizon{8, 0.5}), 40);
}

TEST(ClosedLoopExperiment, AHorizonThePlannerFileDoesNotPlanIsALoadErrorNamingBoth) {
  testing::TempDir dir;
  testing::writeText(dir / "exp.yaml", "rows: [{name: a, planner: " +
                                           (testing::projectRoot() / "configs/planners/stp3_closedloop.yaml").string() +
                                           "}]\nscenarios: [" + (testing::projectRoot() / "scenarios/stopped_vehicle.yaml").string() +
                                           "]\nhorizon: {steps: 8}\nscoring: " +
                                           (testing::projectRoot() / "configs/scoring/nuplan_closedloop.yaml").string() + "\n");
  OCCLOOP_EXPECT_THROW_WITH(runClosedLoop(dir / "exp.yaml", dir / "out"), ConfigError, "exp.yaml", "row 'a'",
                            "stp3_closedloop.yaml", "steps 6", "8 x 0.5 s", "exp.yaml: horizon");
  testing::writeText(dir / "rate.yaml", "rows: [{name: a}]\nscenarios: []\nparams: {replan_rate_hz: 4}\n");
  OCCLOOP_EXPECT_THROW_WITH(runClosedLoop(dir / "rate.yaml", dir / "out2"), ConfigError, "rate.yaml", "replan_rate_hz 4");
}

}  // namespace
}  // namespace occloop
