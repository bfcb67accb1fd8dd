// NAVSIM v2's EPDMS terms on hand-built rollouts whose values are worked out here: driving
// direction against the route's lanes, lane keeping, history and extended comfort, the aggregate
// and the human filter.

#include <gtest/gtest.h>

#include <cmath>

#include "sim/closedloop/pdm_score.hpp"
#include "sim/closedloop/traffic_backend.hpp"

namespace occloop {
namespace {

nuscenes::MapPolygon rectangle(const std::string& token, double x0, double y0, double x1, double y1) {
  return {token, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};
}

// Two lanes along x (the route's at y 0..3.5, another at 3.5..7) and a road segment at x 60..80
// marked as an intersection.
nuscenes::MapExpansion twoLanes() {
  nuscenes::MapExpansion map;
  map.polygons["p-route"] = rectangle("p-route", -50, 0, 200, 3.5);
  map.polygons["p-other"] = rectangle("p-other", -50, 3.5, 200, 7);
  map.polygons["p-crossing"] = rectangle("p-crossing", 60, -10, 80, 20);
  nuscenes::MapRecord route, other, crossing;
  route.token = "lane-route", route.polygon_tokens = {"p-route"};
  other.token = "lane-other", other.polygon_tokens = {"p-other"};
  crossing.token = "segment", crossing.polygon_tokens = {"p-crossing"}, crossing.json_fields["is_intersection"] = "true";
  map.layers["lane"] = {route, other};
  map.layers["road_segment"] = {crossing};
  return map;
}

// Steps 0.1 s apart whose body centre moves along x at `speed` at height y, from x0.
std::vector<StepState> drive(double y, double speed, int steps, double x0 = 0.0, double lateral = 0.0) {
  std::vector<StepState> out;
  for (int k = 1; k <= steps; ++k) {
    StepState s;
    s.t = 0.1 * k;
    s.ego.x = x0 + speed * s.t;
    s.ego.y = y;
    s.ego.speed = speed;
    s.lateral_offset_m = lateral;
    out.push_back(s);
  }
  return out;
}

TEST(Epdms, DrivingOffTheRoutesLanesCostsByTheMetresOfOneSecond) {
  const RouteLanes lanes(twoLanes(), {{0, 1.75}, {50, 1.75}});
  EXPECT_EQ(lanes.at({10, 1.75}), RouteLanes::Where::OnRoute);
  EXPECT_EQ(lanes.at({10, 5.0}), RouteLanes::Where::OffRoute);
  EXPECT_EQ(lanes.at({70, 5.0}), RouteLanes::Where::Intersection);
  EXPECT_EQ(lanes.at({10, 30.0}), RouteLanes::Where::Intersection) << "in no lane at all";
  const EpdmsConfig c;
  // The window of 1 s sums 10 steps: 1.5 m/s -> 1.5 m (< 2: 1), 4 m/s -> 4 m (< 6: 0.5), 10 m/s -> 10 m (0).
  EXPECT_DOUBLE_EQ(*drivingDirectionCompliance(drive(5.0, 1.5, 30), &lanes, c), 1.0);
  EXPECT_DOUBLE_EQ(*drivingDirectionCompliance(drive(5.0, 4.0, 30), &lanes, c), 0.5);
  EXPECT_DOUBLE_EQ(*drivingDirectionCompliance(drive(5.0, 10.0, 30), &lanes, c), 0.0);
  EXPECT_DOUBLE_EQ(*drivingDirectionCompliance(drive(1.75, 10.0, 30), &lanes, c), 1.0) << "on the route";
  EXPECT_DOUBLE_EQ(*drivingDirectionCompliance(drive(5.0, 10.0, 10, 62.0), &lanes, c), 1.0) << "inside the intersection";
  EXPECT_FALSE(drivingDirectionCompliance(drive(5.0, 10.0, 30), nullptr, c)) << "no map: not measured";
  // A road block holding both lanes (one direction, two lanes): the other lane is on the route too.
  nuscenes::MapExpansion one_way = twoLanes();
  one_way.polygons["p-block"] = rectangle("p-block", -50, 0, 200, 7);
  nuscenes::MapRecord block;
  block.token = "block", block.polygon_tokens = {"p-block"};
  one_way.layers["road_block"] = {block};
  const RouteLanes both(one_way, {{0, 1.75}, {50, 1.75}});
  EXPECT_EQ(both.at({10, 5.0}), RouteLanes::Where::OnRoute);
  EXPECT_DOUBLE_EQ(*drivingDirectionCompliance(drive(5.0, 10.0, 30), &both, c), 1.0);
}

TEST(Epdms, LaneKeepingFailsAfterTwoSecondsOffTheCentreline) {
  const RouteLanes lanes(twoLanes(), {{0, 1.75}});
  const EpdmsConfig c;
  EXPECT_DOUBLE_EQ(laneKeeping(drive(1.75, 5.0, 19, 0.0, 0.6), &lanes, c), 1.0);  // 1.9 s beyond 0.5 m
  EXPECT_DOUBLE_EQ(laneKeeping(drive(1.75, 5.0, 20, 0.0, 0.6), &lanes, c), 0.0);  // 2.0 s
  EXPECT_DOUBLE_EQ(laneKeeping(drive(1.75, 5.0, 30, 0.0, 0.4), &lanes, c), 1.0);  // within 0.5 m
  // 10 steps off, 10 in the intersection (neither count nor reset), 10 off: 20 counted in a run.
  std::vector<StepState> steps = drive(1.75, 5.0, 10, 0.0, 0.6);
  for (const auto& s : drive(1.75, 0.0, 10, 70.0, 0.6)) steps.push_back(s);
  for (const auto& s : drive(1.75, 5.0, 10, 10.0, 0.6)) steps.push_back(s);
  EXPECT_DOUBLE_EQ(laneKeeping(steps, &lanes, c), 0.0);
  steps[25].lateral_offset_m = 0.1;  // back on the centreline once: the run restarts
  EXPECT_DOUBLE_EQ(laneKeeping(steps, &lanes, c), 1.0);
}

TEST(Epdms, HistoryComfortJoinsTheLoggedPastToTheRollout) {
  const ScoringConfig scoring;
  const std::vector<StepState> rollout = drive(0, 10.0, 30);
  EXPECT_DOUBLE_EQ(historyComfort({}, rollout, scoring, 2.8), 1.0) << "no past";
  std::vector<StepState> past = drive(0, 10.0, 15, -15.0);
  for (auto& s : past) s.t -= 1.6;
  EXPECT_DOUBLE_EQ(historyComfort(past, rollout, scoring, 2.8), 1.0);
  for (auto& s : past) s.ego.acceleration = 5.0;  // beyond nuPlan's 2.40 m/s^2
  EXPECT_DOUBLE_EQ(historyComfort(past, rollout, scoring, 2.8), 0.0);
}

TEST(Epdms, ExtendedComfortComparesTheSharedTimeOfTwoConsecutiveRollouts) {
  const EpdmsConfig c;
  const std::vector<StepState> before = drive(0, 10.0, 30);
  const std::vector<StepState> now = drive(0, 10.0, 30, 5.0);
  EXPECT_DOUBLE_EQ(*extendedComfort(before, now, 0.5, c, 2.8), 1.0);
  std::vector<StepState> braking = now;
  for (auto& s : braking) s.ego.acceleration = -2.0;  // an RMS of 2 m/s^2 > 0.7 on the acceleration
  EXPECT_DOUBLE_EQ(*extendedComfort(before, braking, 0.5, c, 2.8), 0.0);
  EXPECT_FALSE(extendedComfort(drive(0, 10.0, 5), now, 0.5, c, 2.8)) << "too little shared time";
}

TEST(Epdms, TheAggregateAndTheHumanFilter) {
  PdmsConfig c;
  PdmScore v1;
  v1.ep = 0.5;
  EpdmScore s = epdmScore(epdmTerms(v1, 1.0, 1.0, 1.0, 1.0), nullptr, c);
  EXPECT_NEAR(s.score, (5 * 0.5 + 5 + 2 + 2 + 2) / 16.0, 1e-12);
  s = epdmScore(epdmTerms(v1, 0.5, 1.0, 1.0, std::nullopt), nullptr, c);
  EXPECT_NEAR(s.score, 0.5 * (5 * 0.5 + 5 + 2 + 2) / 14.0, 1e-12) << "no rollout before: EC's weight left out";
  // The logged driver leaves the drivable area too: the agent's DAC 0 is dropped by the filter.
  PdmScore off;
  off.dac = 0.0;
  EpdmScore human = epdmTerms(off, 1.0, 1.0, 1.0, std::nullopt);
  s = epdmScore(epdmTerms(off, 1.0, 0.0, 1.0, 1.0), &human, c);
  EXPECT_DOUBLE_EQ(s.dac, 1.0);
  EXPECT_DOUBLE_EQ(s.lk, 0.0) << "the human kept its lane: the agent's LK stays";
  EXPECT_NEAR(s.score, (5 + 5 + 0 + 2 + 2) / 16.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.score_unfiltered, 0.0);
  c.v2.human_filter = false;
  EXPECT_DOUBLE_EQ(epdmScore(epdmTerms(off, 1.0, 0.0, 1.0, 1.0), &human, c).score, 0.0);
}

}  // namespace
}  // namespace occloop
