// PlanningStack: one pipeline, built from its config, from an observation to a plan.

#include "sim/pipeline/planning_stack.hpp"

#include <gtest/gtest.h>

#include "core/config/yaml_config.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

Box3D carAhead(double x) {
  Box3D b;
  b.center = {x, 0.0, 0.8};
  b.size = {4.5, 1.9, 1.6};
  b.category = "vehicle.car";
  b.velocity = Eigen::Vector3d::Zero();
  return b;
}

Observation observationWithCarAhead(double speed) {
  Observation o;
  o.sample_token = "test";
  o.ego.speed = speed;
  o.route.command = Command::Forward;
  o.route.centreline = {{0, 0}, {10, 0}, {20, 0}};
  o.gt_boxes = {carAhead(14.0)};
  return o;
}

PipelineConfig boxesPipeline() {
  PipelineConfig p;
  p.planner = (testing::projectRoot() / "configs/planners/stp3.yaml").string();
  return p;
}

TEST(PlanningInput, ComesFromWhatTheLoopObserves) {
  const Observation o = observationWithCarAhead(7.0);
  SceneEstimate e;
  e.boxes = o.gt_boxes;
  const auto raster = makeRasterizer("boxes");
  const PlanningInput in = planningInput(o, e, *raster, Eigen::Vector2d(20, 1));
  EXPECT_DOUBLE_EQ(in.ego.speed, 7.0);
  EXPECT_EQ(in.command, Command::Forward);
  EXPECT_EQ(in.route_centreline.size(), 3u);
  ASSERT_TRUE(in.target.has_value());
  EXPECT_DOUBLE_EQ(in.target->y(), 1.0);
  EXPECT_EQ(in.boxes.size(), 1u);
  float occupied = 0;
  for (float v : in.bev.obstacle) occupied += v;
  EXPECT_GT(occupied, 10.f);  // the car, rasterized
  EXPECT_FALSE(planningInput(o, e, *raster).target.has_value());
}

TEST(PlanningStack, RunsEstimateRasterizePlan) {
  const PlanningStack stack(boxesPipeline());
  ASSERT_TRUE(stack.available()) << stack.missing();
  EXPECT_FALSE(stack.readsOccupancy());  // boxes: the loop need not voxelize the world
  PipelineConfig occ = boxesPipeline();
  occ.source = "gt_occupancy";
  occ.rasterizer = "occupancy";
  EXPECT_TRUE(PlanningStack(occ).readsOccupancy());
  occ.noise.erode = 1;
  EXPECT_TRUE(PlanningStack(occ).readsOccupancy());  // through the noise model
  const PlanningStack::Step with_car = stack.run(observationWithCarAhead(8.0));
  ASSERT_EQ(with_car.plan.trajectory.size(), 6u);
  EXPECT_EQ(with_car.estimate.boxes.size(), 1u);
  Observation empty = observationWithCarAhead(8.0);
  empty.gt_boxes.clear();
  const PlanningStack::Step free = stack.run(empty);
  // The car 14 m ahead holds the plan back; without it the same stack drives further.
  EXPECT_LT(with_car.plan.trajectory.points.back().x, free.plan.trajectory.points.back().x - 2.0);
}

TEST(PlanningStack, ExpertEndpointTargetOnlyWhenAsked) {
  PipelineConfig p = boxesPipeline();
  const Observation o = observationWithCarAhead(5.0);
  EXPECT_FALSE(PlanningStack(p).run(o, Eigen::Vector2d(15, 0)).input.target.has_value());
  p.target = "gt_endpoint";
  const PlanningStack stack(p);
  EXPECT_TRUE(stack.run(o, Eigen::Vector2d(15, 0)).input.target.has_value());
  OCCLOOP_EXPECT_THROW_WITH(stack.run(o), std::invalid_argument, "gt_endpoint");
}

TEST(PlanningStack, KnownButUnavailablePartsLeaveItMissing) {
  testing::TempDir dir;
  PipelineConfig p = boxesPipeline();
  p.source = "pred_boxes";
  p.source_options.path = (dir / "absent.json").string();
  const PlanningStack stack(p);
  EXPECT_FALSE(stack.available());
  EXPECT_NE(stack.missing().find("absent.json"), std::string::npos) << stack.missing();
  OCCLOOP_EXPECT_THROW_WITH(stack.run(observationWithCarAhead(5.0)), std::invalid_argument, "not available");
}

// A rasterizer that reads a part the source never fills: missing, naming both, before any sample.
TEST(PlanningStack, ARasterizerReadingWhatTheSourceNeverFillsLeavesItMissing) {
  PipelineConfig p = boxesPipeline();
  p.source = "gt_occupancy";
  const PlanningStack boxes_of_occupancy(p);
  EXPECT_FALSE(boxes_of_occupancy.available());
  EXPECT_NE(boxes_of_occupancy.missing().find("source 'gt_occupancy' estimates no boxes, which the 'boxes' rasterizer reads"),
            std::string::npos)
      << boxes_of_occupancy.missing();
  p = boxesPipeline();
  p.rasterizer = "segmentation";
  const PlanningStack segmentation_of_boxes(p);
  EXPECT_NE(segmentation_of_boxes.missing().find("estimates no segmentation"), std::string::npos)
      << segmentation_of_boxes.missing();
  p.source = "gt_segmentation_occupancy";
  EXPECT_TRUE(PlanningStack(p).available()) << PlanningStack(p).missing();
  p.source = "gt_boxes";
  p.noise.drop = 0.5;  // the noise wrapper says what its source says
  EXPECT_FALSE(PlanningStack(p).available());
  p = boxesPipeline();
  p.source = "gt_occupancy";
  p.noise.false_positives = 2;  // ...and boxes where it draws false positives
  EXPECT_TRUE(PlanningStack(p).available()) << PlanningStack(p).missing();
}

TEST(PlanningStack, MalformedPlannerFileStopsWithFileAndLine) {
  testing::TempDir dir;
  testing::writeText(dir / "bad.yaml", "planner: sampling\nparams:\n  sampler: {name: stp3, stp3: {samples: 10}}\n");
  PipelineConfig p = boxesPipeline();
  p.planner = (dir / "bad.yaml").string();
  OCCLOOP_EXPECT_THROW_WITH(PlanningStack{p}, ConfigError, "bad.yaml:3", "samples");
  p.planner = (dir / "no_such_file.yaml").string();
  OCCLOOP_EXPECT_THROW_WITH(PlanningStack{p}, ConfigError, "no_such_file.yaml");
}

TEST(PlanningStack, EveryPartPlansTheOneHorizon) {
  testing::TempDir dir;
  testing::writeText(dir / "eight.yaml", "planner: sampling\nparams:\n  sampler: {name: stp3, stp3: {num_samples: 200, steps: 8}}\n");
  PipelineConfig p = boxesPipeline();
  p.planner = (dir / "eight.yaml").string();
  // Under ST-P3's 6 x 0.5 s the file's 8 steps are a load error naming the file, its key and where
  // the horizon was set; never a plan clamped to fit.
  OCCLOOP_EXPECT_THROW_WITH((PlanningStack{p, LoopProvides{}, Horizon{}, "exp.yaml: horizon"}), ConfigError, "eight.yaml",
                            "params.sampler.stp3", "steps 8", "6 x 0.5 s", "exp.yaml: horizon");
  // Under a horizon of 8 x 0.5 s it plans 8 poses on a BEV stack that covers t = 0 .. 4 s.
  const PlanningStack eight(p, LoopProvides{}, Horizon{8, 0.5}, "exp.yaml: horizon");
  ASSERT_TRUE(eight.available()) << eight.missing();
  const PlanningStack::Step step = eight.run(observationWithCarAhead(8.0));
  EXPECT_EQ(step.plan.trajectory.size(), 8u);
  EXPECT_EQ(step.input.bev.steps, 9);
  EXPECT_DOUBLE_EQ(step.input.bev.dt, 0.5);
  // The baselines and the PDM-like planner name their own keys.
  PipelineConfig cv = boxesPipeline();
  cv.planner = (testing::projectRoot() / "configs/planners/constant_velocity.yaml").string();
  OCCLOOP_EXPECT_THROW_WITH((PlanningStack{cv, LoopProvides{}, Horizon{6, 0.25}, "h"}), ConfigError, "constant_velocity.yaml",
                            "params plans 6 x 0.5 s", "6 x 0.25 s");
  PipelineConfig pdm = boxesPipeline();
  pdm.planner = (testing::projectRoot() / "configs/planners/pdm_closed.yaml").string();
  OCCLOOP_EXPECT_THROW_WITH((PlanningStack{pdm, LoopProvides{}, Horizon{12, 0.25}, "h"}), ConfigError, "pdm_closed.yaml",
                            "params.output_dt");
  EXPECT_TRUE((PlanningStack{pdm, LoopProvides{}, Horizon{6, 0.5}, "h"}).available());
}

}  // namespace
}  // namespace occloop
