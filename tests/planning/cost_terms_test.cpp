// Every cost term against values worked out by hand on small maps.

#include "planning/costs/cost_terms.hpp"

#include <gtest/gtest.h>

#include <random>

#include "planning/costs/normalization.hpp"

namespace occloop {
namespace {

// A straight trajectory at constant speed v along +x.
Trajectory straight(double v, int steps = 6, double dt = 0.5) {
  Trajectory t;
  for (int k = 0; k < steps; ++k) t.points.push_back({(k + 1) * dt, v * (k + 1) * dt, 0.0, 0.0, v});
  return t;
}

float evaluate(const std::string& term, const PlanningInput& in, const Trajectory& t, float v0,
               std::map<std::string, double> params = {}) {
  CostContext ctx(in, EgoFootprint{});
  return makeCostTerm({term, 1.0, 100.0, std::move(params)})->evaluateOne(ctx, t, v0);
}

TEST(CostTerms, SafetyCountsFootprintAndGrownFootprintTimesSpeed) {
  PlanningInput in;
  in.bev = BevLayers::empty();
  std::fill(in.bev.obstacle.begin(), in.bev.obstacle.end(), 1.f);  // everything occupied
  // Standing still: 32 cells per pose, 6 poses.
  EXPECT_FLOAT_EQ(evaluate("safety", in, straight(0.0), 0.f), 6 * 32.f);
  // At 0.5 m/s: 32 + 96 * 0.5 = 80 per pose.
  EXPECT_FLOAT_EQ(evaluate("safety", in, straight(0.5), 0.5f), 6 * 80.f);
  // At 1 m/s: 128, clamped to 100 per pose.
  EXPECT_FLOAT_EQ(evaluate("safety", in, straight(1.0), 1.f), 6 * 100.f);
  // A free map costs nothing.
  in.bev = BevLayers::empty();
  EXPECT_FLOAT_EQ(evaluate("safety", in, straight(3.0), 3.f), 0.f);
}

TEST(CostTerms, SafetyReadsTheLayerOfEachPoseTime) {
  PlanningInput in;
  in.bev = BevLayers::empty();
  // Only the t = 1.5 s layer (index 3) is occupied: only pose 3 (t = 1.5 s) pays.
  std::fill(in.bev.obstacleLayer(3), in.bev.obstacleLayer(3) + in.bev.cells(), 1.f);
  EXPECT_FLOAT_EQ(evaluate("safety", in, straight(0.0), 0.f), 32.f);
}

TEST(CostTerms, HeadwayLooksTenMetresAheadOnDrivableCells) {
  PlanningInput in;
  in.bev = BevLayers::empty();
  const BevGridSpec& g = in.bev.grid;
  // An obstacle block covering x in [10, 16] m, |y| < 2 m, at every time.
  for (int k = 0; k < in.bev.steps; ++k) {
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) {
        const auto c = g.centerOf(i, j);
        if (c.x() > 10 && c.x() < 16 && std::abs(c.y()) < 2) in.bev.obstacleLayer(k)[g.flatIndex(i, j)] = 1.f;
      }
    }
  }
  // Standing at the origin: the footprint shifted 10 m covers x in [9.4, 13.5] -> centres 9.75 (free) and
  // 10.25 .. 13.25 (7 occupied columns) x 4 rows = 28 cells per pose.
  EXPECT_FLOAT_EQ(evaluate("headway", in, straight(0.0), 0.f), 6 * 28.f);
  // Where the block is not drivable, headway ignores it.
  std::fill(in.bev.drivable.begin(), in.bev.drivable.end(), 0.f);
  EXPECT_FLOAT_EQ(evaluate("headway", in, straight(0.0), 0.f), 0.f);
}

TEST(CostTerms, DrivableCountsCellsOffTheRoad) {
  PlanningInput in;
  in.bev = BevLayers::empty();
  const BevGridSpec& g = in.bev.grid;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      if (g.centerOf(i, j).y() > 0) in.bev.drivable[g.flatIndex(i, j)] = 0.f;  // left half off-road
    }
  }
  // Half of the 4 footprint rows (y = 0.25, 0.75) are off-road: 16 cells per pose.
  EXPECT_FLOAT_EQ(evaluate("drivable", in, straight(0.0), 0.f), 6 * 16.f);
}

TEST(CostTerms, LaneDividerPenalisesCellsWithinOneMetre) {
  PlanningInput in;
  in.bev = BevLayers::empty();
  const BevGridSpec& g = in.bev.grid;
  const int j_line = g.cellOf({0, 1.25})->y();
  for (int i = 0; i < g.nx; ++i) in.bev.lane_divider[g.flatIndex(i, j_line)] = 1.f;  // a line at y = 1.25
  // Footprint row y = 0.75 is 0.5 m from it: (1 - 0.5)^2 = 0.25 on 8 cells; row 0.25 is 1 m away: 0.
  EXPECT_FLOAT_EQ(evaluate("lane_divider", in, straight(0.0), 0.f), 6 * 8 * 0.25f);
}

TEST(CostTerms, ComfortPenalisesAccelerationAboveThreeMetresPerSecondSquared) {
  PlanningInput in;
  in.bev = BevLayers::empty();
  in.ego.speed = 5.0;
  EXPECT_FLOAT_EQ(evaluate("comfort", in, straight(5.0), 5.f), 0.f);
  // A candidate starting at 9 m/s while the ego drives 5: a_lon = 8 at the start -> (8 - 3)^2 = 25,
  // then jerk 16 -> 225; measured from the candidate's own speed it would be free.
  EXPECT_NEAR(evaluate("comfort", in, straight(9.0), 9.f), 25.f + 225.f, 1e-3);
  EXPECT_FLOAT_EQ(evaluate("comfort", in, straight(9.0), 9.f, {{"from_ego_speed", 0.0}}), 0.f);
  in.ego.speed = 0.0;
  // Constant 5 m/s^2 from rest: a_lon = 5 -> (5 - 3)^2 = 4; jerk 0.
  Trajectory accel;
  for (int k = 0; k < 6; ++k) {
    const double t = (k + 1) * 0.5;
    accel.points.push_back({t, 2.5 * t * t, 0, 0, 5 * t});
  }
  EXPECT_NEAR(evaluate("comfort", in, accel, 0.f), 4.f, 1e-4);
  // A speed step of 4 m/s in one interval: a_lon 8 -> 25, jerk (8 - 0)/0.5 = 16 -> (16 - 1)^2 = 225.
  in.ego.speed = 2.0;
  Trajectory step = straight(2.0);
  for (int k = 2; k < 6; ++k) step.points[k].v = 6.0;
  EXPECT_NEAR(evaluate("comfort", in, step, 2.f), 25.f + 225.f, 1e-3);
}

TEST(CostTerms, ProgressRewardsForwardDistanceAndTargets) {
  PlanningInput in;
  in.bev = BevLayers::empty();
  EXPECT_FLOAT_EQ(evaluate("progress", in, straight(4.0), 4.f), -12.f);
  in.target = Eigen::Vector2d(12, 3);
  EXPECT_FLOAT_EQ(evaluate("progress", in, straight(4.0), 4.f, {{"target_weight", 2.0}}), -12.f + 2 * 3.f);
}

TEST(CostTerms, SpeedLimitPenalisesSpeedAboveTheLimit) {
  PlanningInput in;
  in.bev = BevLayers::empty();
  EXPECT_FLOAT_EQ(evaluate("speed_limit", in, straight(10.0), 10.f), 0.f);
  EXPECT_FLOAT_EQ(evaluate("speed_limit", in, straight(12.0), 12.f, {{"limit_mps", 10.0}}), 6 * 4.f);
}

// A route along y = 1 (1 m to the ego's left), heading +x.
std::vector<Eigen::Vector2d> routeAlongY(double y) {
  std::vector<Eigen::Vector2d> line;
  for (double x = -5; x <= 60; x += 2) line.emplace_back(x, y);
  return line;
}

TEST(CostTerms, RouteTrackingPenalisesLateralAndHeadingErrorToTheRoute) {
  PlanningInput in;
  in.bev = BevLayers::empty();
  // No route: nothing to track.
  EXPECT_FLOAT_EQ(evaluate("route_tracking", in, straight(4.0), 4.f), 0.f);
  // 1 m right of the route at every pose, heading along it: 6 x 1^2 x lateral_weight.
  in.route_centreline = routeAlongY(1.0);
  EXPECT_NEAR(evaluate("route_tracking", in, straight(4.0), 4.f, {{"lateral_weight", 2.0}}), 6 * 2.f, 1e-4);
  // A dead zone of 0.5 m leaves 0.5 m: 6 x 0.25.
  EXPECT_NEAR(evaluate("route_tracking", in, straight(4.0), 4.f, {{"dead_zone_m", 0.5}}), 6 * 0.25f, 1e-4);
  // On the route but turned by 0.1 rad: 6 x heading_weight (4) x 0.01.
  Trajectory turned = straight(4.0);
  for (auto& p : turned.points) p.y = 1.0, p.yaw = 0.1;
  EXPECT_NEAR(evaluate("route_tracking", in, turned, 4.f), 6 * 0.04f, 1e-4);
  // The route bends left by 90 degrees at x = 10: a pose at (10, 6) heading +y is on it.
  in.route_centreline = {{-5, 0}, {10, 0}, {10, 40}};
  Trajectory bend;
  bend.points = {{0.5, 2, 0, 0, 4}, {1.0, 10, 6, M_PI / 2, 4}};
  EXPECT_NEAR(evaluate("route_tracking", in, bend, 4.f), 0.f, 1e-4);
}

TEST(CostTerms, WrongSideCountsOnlyWhatIsLeftOfTheRoutesLane) {
  PlanningInput in;
  in.bev = BevLayers::empty();
  in.route_centreline = routeAlongY(-3.0);  // the route's lane 3 m to the right: the ego is 3 m left of it
  // 3 m left, lane half width 1.6 m: (3 - 1.6)^2 = 1.96 per pose.
  EXPECT_NEAR(evaluate("wrong_side", in, straight(4.0), 4.f), 6 * 1.96f, 1e-3);
  // Right of the route costs nothing.
  in.route_centreline = routeAlongY(3.0);
  EXPECT_FLOAT_EQ(evaluate("wrong_side", in, straight(4.0), 4.f), 0.f);
}

TEST(CostTerms, CurveSpeedBoundsTheSpeedByTheRoutesCurvesAheadAndTheBrakingToThem) {
  PlanningInput in;
  in.bev = BevLayers::empty();
  Trajectory fast;  // 12 m/s at x = 5, 10, 15
  fast.points = {{0.5, 5, 0, 0, 12}, {1.0, 10, 0, 0, 12}, {1.5, 15, 0, 0, 12}};
  EXPECT_FLOAT_EQ(evaluate("curve_speed", in, fast, 12.f), 0.f);  // no route
  in.route_centreline = routeAlongY(0.0);  // straight: no curve bounds the speed
  EXPECT_FLOAT_EQ(evaluate("curve_speed", in, fast, 12.f), 0.f);
  // A left turn of 90 degrees at x = 30, arc length 35 from the route's start at x = -5: over
  // +-4 m the heading turns by pi/2, kappa = (pi/2) / 8, the curve's speed sqrt(2.5 / kappa). A
  // pose at arc length s may go sqrt(v_curve^2 + 2 * 2 * (35 - s)).
  in.route_centreline = {{-5, 0}, {30, 0}, {30, 40}};
  const double v_curve2 = 2.5 * 8.0 / (M_PI / 2);
  double expected = 0.0;
  for (const double x : {5.0, 10.0, 15.0}) {
    const double over = 12.0 - std::sqrt(v_curve2 + 4.0 * (30.0 - x));
    expected += over * over;
  }
  EXPECT_NEAR(evaluate("curve_speed", in, fast, 12.f), expected, 1e-3);
  // Slow enough for the curve costs nothing; a softer lateral bound costs more, a harder less.
  Trajectory slow = fast;
  for (auto& p : slow.points) p.v = 5.0;
  EXPECT_FLOAT_EQ(evaluate("curve_speed", in, slow, 5.f), 0.f);
  EXPECT_GT(evaluate("curve_speed", in, fast, 12.f, {{"lateral_accel_mps2", 1.0}}), expected + 1.0);
  EXPECT_LT(evaluate("curve_speed", in, fast, 12.f, {{"lateral_accel_mps2", 6.0}}), expected - 1.0);
  // Braking assumed harder lets the ego come closer at speed: nothing is over at 20 m/s^2.
  EXPECT_FLOAT_EQ(evaluate("curve_speed", in, fast, 12.f, {{"decel_mps2", 20.0}}), 0.f);
}

TEST(CostTerms, ConsistencyMeasuresTheDistanceToThePreviousPlan) {
  PlanningInput in;
  in.bev = BevLayers::empty();
  EXPECT_FLOAT_EQ(evaluate("consistency", in, straight(4.0), 4.f), 0.f);  // no previous plan
  // The previous plan drove at 4 m/s 1 m to the left, up to t = 2.9 s (made 0.1 s ago): the poses
  // at 0.5 .. 2.5 s are 1 m from it; the one at 3.0 s is past its end and not compared.
  for (int k = 0; k < 6; ++k) in.previous_plan.emplace_back(0.4 + 0.5 * k, 4.0 * (0.4 + 0.5 * k), 1.0);
  EXPECT_NEAR(evaluate("consistency", in, straight(4.0), 4.f), 5 * 1.f, 1e-4);
  // Before its first point the plan runs from the ego (t = 0): a plan of one point (4, 2) at 1 s
  // is at (2, 1) at 0.5 s (1 m from the pose (2, 0)) and at (4, 2) at 1 s (2 m from (4, 0));
  // later poses are past its end.
  in.previous_plan = {{1.0, 4.0, 2.0}};
  EXPECT_NEAR(evaluate("consistency", in, straight(4.0), 4.f), 1.f + 4.f, 1e-4);
}

// An obstacle row across the road at x (|y| <= 5 m), in every layer of the BEV stack.
void obstacleRowAcross(PlanningInput& in, double x) {
  for (int k = 0; k < in.bev.steps; ++k) {
    for (double y = -5; y <= 5; y += 0.5) {
      const auto cell = in.bev.grid.cellOf({x, y});
      ASSERT_TRUE(cell.has_value());
      in.bev.obstacleLayer(k)[in.bev.grid.flatIndex(cell->x(), cell->y())] = 1.f;
    }
  }
}

TEST(CostTerms, StoppingCountsObstaclesWithinTheStoppingDistanceBeyondTheHorizon) {
  PlanningInput in;
  in.bev = BevLayers::empty();
  obstacleRowAcross(in, 30.1);  // 30 m ahead of the origin
  // At 4 m/s the last pose is at 12 m, the front at 12 + 1.44 + 2.04 m, the stopping distance at
  // 3 m/s^2 2.7 m: short of the obstacle (its cells' centres at x = 30.25). At 8 m/s the last pose
  // is at 24 m, the front at 27.5 m, and 10.7 m of stopping distance reach the obstacle: its cells
  // under the ego's width count.
  EXPECT_FLOAT_EQ(evaluate("stopping", in, straight(4.0), 4.f), 0.f);
  const float fast = evaluate("stopping", in, straight(8.0), 8.f);
  EXPECT_GE(fast, 3.f);  // the 1.85 m width covers 3-4 cells of the row
  EXPECT_LE(fast, 4.f);
  // A harder braking assumption shortens the distance: 8 m/s at 20 m/s^2 stops in 1.6 m, at 29.1 m.
  EXPECT_FLOAT_EQ(evaluate("stopping", in, straight(8.0), 8.f, {{"decel_mps2", 20.0}}), 0.f);
  // every_pose: each pose's strip from its own front. At 8 m/s the poses lie at 4, 8, .., 24 m;
  // the strips of the poses at 20 m (front 23.5 m, to 34.1 m) and 24 m reach the row, the one at
  // 16 m ends at 30.15 m, short of the cells' centres: twice the last pose's value.
  EXPECT_FLOAT_EQ(evaluate("stopping", in, straight(8.0), 8.f, {{"every_pose", 1.0}}), 2.f * fast);
  EXPECT_FLOAT_EQ(evaluate("stopping", in, straight(4.0), 4.f, {{"every_pose", 1.0}}), 0.f);
}

TEST(CostTerms, StoppingAtEveryPoseSeesWhatTheLastPoseLeavesBeyondTheBev) {
  PlanningInput in;
  in.bev = BevLayers::empty();
  // A row 40 m ahead, at 14 m/s: the last pose (42 m) is past it and its strip beyond the BEV's
  // 50 m; the poses at 7 .. 35 m stop within 32.7 m of their fronts (3 m/s^2) and reach it.
  obstacleRowAcross(in, 40.1);
  EXPECT_FLOAT_EQ(evaluate("stopping", in, straight(14.0), 14.f), 0.f);
  const float every = evaluate("stopping", in, straight(14.0), 14.f, {{"every_pose", 1.0}});
  EXPECT_GE(every, 5 * 3.f);
  EXPECT_LE(every, 5 * 4.f);
  EXPECT_THROW(makeCostTerm({"stopping", 1, 100, {{"every_pose", 2.0}}}), std::invalid_argument);
}

TEST(CostTerms, BoxCollisionChecksRotatedBoxesExactly) {
  PlanningInput in;
  in.bev = BevLayers::empty();
  Box3D car;
  car.center = {10, 2.6, 0.8};
  car.size = {4.0, 1.8, 1.6};
  car.velocity = {0, 0, 0};
  in.boxes = {car};
  // Driving straight at y = 0: the ego box (|y| <= 0.925) clears the car (y >= 1.7).
  EXPECT_FLOAT_EQ(evaluate("box_collision", in, straight(4.0), 4.f), 0.f);
  // Drifting left to y = 1.0 at x = 8..12 overlaps it.
  Trajectory drift = straight(4.0);
  for (auto& p : drift.points) p.y = 1.0;
  EXPECT_GT(evaluate("box_collision", in, drift, 4.f), 0.f);
  // A car moving away at 8 m/s is never reached.
  in.boxes[0].velocity = {8, 0, 0};
  EXPECT_FLOAT_EQ(evaluate("box_collision", in, drift, 4.f), 0.f);
}

TEST(CostTerms, UnknownNamesAndParametersAreErrors) {
  EXPECT_THROW(makeCostTerm({"speeding", 1, 100, {}}), std::invalid_argument);
  try {
    makeCostTerm({"safety", 1, 100, {{"margin", 1.0}}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown parameter 'margin' (known: margin_m, speed_scale)"),
              std::string::npos)
        << e.what();
  }
  registerBuiltinCostTerms();
  EXPECT_EQ(costTermRegistry().names().size(), 14u);  // the eight hand-made terms, learned_volume and the five route terms
}

CandidateSet threeCandidates() {
  CandidateSet c;
  for (double v : {0.0, 2.0, 4.0}) c.append(straight(v), static_cast<float>(v));
  return c;
}

TEST(Normalization, HandComputedValuesAndTheirPromises) {
  PlanningInput in;
  in.bev = BevLayers::empty();
  CostContext ctx(in, EgoFootprint{});
  const CandidateSet c = threeCandidates();
  std::vector<float> v = {10.f, 40.f, 20.f};
  makeNormalization("none")->apply(ctx, c, v);
  EXPECT_EQ(v, (std::vector<float>{10.f, 40.f, 20.f}));
  makeNormalization("max")->apply(ctx, c, v);
  EXPECT_EQ(v, (std::vector<float>{0.25f, 1.f, 0.5f}));
  v = {10.f, 40.f, 10.f};
  makeNormalization("rank")->apply(ctx, c, v);
  EXPECT_EQ(v, (std::vector<float>{0.25f, 1.f, 0.25f}));  // ties share ranks 0 and 1 -> 0.5 / 2
  EXPECT_THROW(makeNormalization("zscore"), std::invalid_argument);
}

TEST(Normalization, DensityDividesByTheOccupiedFractionOfTheReachableArea) {
  PlanningInput in;
  in.bev = BevLayers::empty();
  const BevGridSpec& g = in.bev.grid;
  // Occupy every other column: half of any area is occupied.
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; i += 2) in.bev.obstacleLayer(1)[g.flatIndex(i, j)] = 1.f;
  }
  CostContext ctx(in, EgoFootprint{});
  const CandidateSet c = threeCandidates();
  EXPECT_NEAR(reachableOccupiedFraction(ctx, c), 0.5, 0.03);
  std::vector<float> v = {1.f, 2.f};
  makeNormalization("density")->apply(ctx, c, v);
  EXPECT_NEAR(v[1], 2.f / reachableOccupiedFraction(ctx, c), 1e-5);
}

// `max` bounds the normalized safety term by 1 whatever the density of the map.
TEST(Normalization, MaxBoundsSafetyByOneOnSparseAndDenseMaps) {
  for (float density : {0.02f, 0.3f, 0.9f}) {
    PlanningInput in;
    in.bev = BevLayers::empty();
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0, 1);
    for (auto& x : in.bev.obstacle) x = u(rng) < density ? 1.f : 0.f;
    CostContext ctx(in, EgoFootprint{});
    CandidateSet c;
    for (int i = 0; i < 50; ++i) c.append(straight(0.3 * i), 0.3f * i);
    std::vector<float> v;
    makeCostTerm({"safety", 1, 100, {}})->evaluate(ctx, c, v);
    makeNormalization("max")->apply(ctx, c, v);
    EXPECT_FLOAT_EQ(*std::max_element(v.begin(), v.end()), 1.f) << density;
    EXPECT_GE(*std::min_element(v.begin(), v.end()), 0.f);
  }
}

}  // namespace
}  // namespace occloop
