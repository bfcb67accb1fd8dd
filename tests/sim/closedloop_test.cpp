// The closed loop on small scenarios: the ego stops for a vehicle stopped in its lane; boxes hit a
// protruding load that the exact occupancy avoids; the same scenario gives the same episode;
// malformed scenarios name the file and key.

#include "sim/closedloop/closed_loop_runner.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>

#include "core/config/yaml_config.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

PipelineConfig pipeline(const std::string& source, const std::string& rasterizer, const std::string& classes) {
  PipelineConfig p;
  p.source = source;
  p.rasterizer = rasterizer;
  p.classes = classes;
  p.planner = (testing::projectRoot() / "configs/planners/stp3_closedloop.yaml").string();
  return p;
}

struct Episode {
  BuiltScenario scenario;
  EpisodeResult result;
};

Episode runScenario(const std::string& file, const PipelineConfig& p, const testing::TempDir& dir) {
  const auto path = testing::projectRoot() / "scenarios" / file;
  Episode run{buildScenario(loadScenario(path), path, dir / "work"), {}};
  const PlanningStack stack(p);
  run.result = runEpisode(run.scenario, stack, ClosedLoopParams{}, ScoringConfig{}, run.scenario.route_length);
  return run;
}

TEST(ClosedLoop, TheEgoStopsForAVehicleStoppedInItsLane) {
  testing::TempDir dir;
  const Episode run = runScenario("stopped_vehicle.yaml", pipeline("gt_boxes", "boxes", "vehicle_pedestrian"), dir);
  const EpisodeResult& r = run.result;
  ASSERT_FALSE(r.steps.empty());
  if (std::getenv("OCCLOOP_DEBUG")) {
    for (std::size_t k = 0; k < r.series.size(); k += 10) std::cerr << r.series[k].dump() << "\n";
    for (const auto& [stage, ms] : r.stage_ms) std::cerr << stage << " " << ms << " ms\n";
  }
  EXPECT_EQ(r.metrics.collisions_at_fault, 0) << r.end_reason;
  EXPECT_LT(r.steps.back().ego.speed, 0.5);
  // It stopped behind the car (the car's rear at 140 - 2.3 m along the lane), not far before it.
  const double ego_front = r.steps.back().progress_m + 30.0 + 0.5 * egoVehicle().length;
  EXPECT_LT(ego_front, 140.0 - 2.3);
  EXPECT_GT(ego_front, 140.0 - 2.3 - 15.0);
  EXPECT_GT(r.metrics.progress_m, 80.0);
  EXPECT_EQ(r.series.size(), r.steps.size());
  EXPECT_GT(r.stage_ms.at("plan"), 0.0);
}

// The scenario of the framework's purpose: the annotated box of a parked truck is off the road, but
// the pipes it carries reach into the ego's path: boxes drive into them, the exact occupancy (full
// classes) does not.
TEST(ClosedLoop, BoxesHitAProtrudingLoadThatOccupancyAvoids) {
  testing::TempDir box_dir, occ_dir;
  const Episode boxes = runScenario("protruding_load.yaml", pipeline("gt_boxes", "boxes", "vehicle_pedestrian"), box_dir);
  const Episode occ = runScenario("protruding_load.yaml", pipeline("gt_occupancy", "occupancy", "full"), occ_dir);
  ASSERT_EQ(boxes.result.metrics.collisions_at_fault, 1) << boxes.result.end_reason;
  EXPECT_EQ(boxes.result.collisions[0].object, "pipe_truck");
  EXPECT_FALSE(boxes.result.collisions[0].inside_box);  // the pipes, not the body
  EXPECT_EQ(boxes.result.metrics.at_fault_outside_box, 1);
  EXPECT_EQ(boxes.result.metrics.multipliers.at("no_at_fault_collision"), 0.0);
  EXPECT_EQ(boxes.result.metrics.score, 0.0);
  EXPECT_EQ(occ.result.metrics.collisions_at_fault, 0) << occ.result.end_reason;
  EXPECT_GT(occ.result.metrics.progress_m, 150.0 - 30.0);  // it went around the pipes, past the truck
  EXPECT_GT(occ.result.metrics.score, 0.0);
}

TEST(ClosedLoop, TheSameScenarioGivesTheSameEpisode) {
  testing::TempDir a, b;
  const PipelineConfig p = pipeline("gt_boxes", "boxes", "vehicle_pedestrian");
  const Episode first = runScenario("stopped_vehicle.yaml", p, a), second = runScenario("stopped_vehicle.yaml", p, b);
  ASSERT_EQ(first.result.series.size(), second.result.series.size());
  for (std::size_t k = 0; k < first.result.series.size(); ++k) {
    ASSERT_EQ(first.result.series[k].dump(), second.result.series[k].dump()) << "step " << k;
  }
}

TEST(ClosedLoop, MalformedScenariosNameFileAndKey) {
  testing::TempDir dir;
  const auto write = [&](const std::string& name, const std::string& text) {
    testing::writeText(dir / name, text);
    return dir / name;
  };
  const std::string net = "net: {generate: {kind: grid, grid_number: 2, grid_length: 100, lanes: 1, sidewalks: false, crossings: false}}\n";
  OCCLOOP_EXPECT_THROW_WITH(loadScenario(write("a.yaml", "name: a\n" + net + "ego: {route: [A0B0]}\nspeed: 3\n")), ConfigError,
                            "a.yaml:4", "unknown key 'speed'");
  OCCLOOP_EXPECT_THROW_WITH(loadScenario(write("b.yaml", "name: b\n" + net + "ego: {route: [A0B0]}\nmode: replay\n")),
                            ConfigError, "b.yaml:4", "mode");
  const auto c = write("c.yaml", "name: c\n" + net + "ego: {route: [A0B0, Z9Z9]}\n");
  OCCLOOP_EXPECT_THROW_WITH(buildScenario(loadScenario(c), c, dir / "wc"), ConfigError, "c.yaml", "ego.route[1]", "Z9Z9");
  const auto d = write("d.yaml", "name: d\n" + net + "ego: {route: [A0B0]}\nactors: [{id: x, edge: A0B0, position: 500}]\n");
  OCCLOOP_EXPECT_THROW_WITH(buildScenario(loadScenario(d), d, dir / "wd"), ConfigError, "d.yaml", "actors[0].position",
                            "500");
  const auto e = write("e.yaml", "name: e\n" + net + "ego: {route: [A0B0]}\nactors: [{id: x, type: tank, edge: A0B0}]\n");
  OCCLOOP_EXPECT_THROW_WITH(buildScenario(loadScenario(e), e, dir / "we"), ConfigError, "e.yaml", "actors[0].type",
                            "tank", "truck_pipes");
}

}  // namespace
}  // namespace occloop
