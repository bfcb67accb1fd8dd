// log_replay: the agents of a logged scene move along their interpolated tracks whatever the ego
// does (nuPlan's non-reactive agents).

#include "sim/closedloop/log_traffic.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/closedloop/traffic_backend.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

Box3D carAt(double x, double y, double yaw) {
  Box3D b;
  b.center = {x, y, 0.8};
  b.size = {4.5, 1.9, 1.6};
  b.rotation = quaternionFromYaw(yaw);
  b.category = "vehicle.car";
  return b;
}

LoggedTrack track(std::string id, std::vector<LoggedTrack::Pose> poses) { return {std::move(id), "vehicle.car", std::move(poses)}; }

TEST(LogReplay, AnAgentMovesAlongItsInterpolatedTrack) {
  const LoggedTrack car = track("car", {{0.0, carAt(0, 0, 0)}, {0.5, carAt(5, 0, 0)}, {1.0, carAt(5, 5, M_PI / 2)}});
  const auto at = [&](double t) { return LoggedTracks::boxAt(car, t); };
  ASSERT_TRUE(at(0.2));
  EXPECT_NEAR(at(0.2)->center.x(), 2.0, 1e-9);  // linear between the key frames
  EXPECT_NEAR(at(0.2)->velocity.x(), 10.0, 1e-9);
  EXPECT_NEAR(at(0.75)->center.x(), 5.0, 1e-9);
  EXPECT_NEAR(at(0.75)->center.y(), 2.5, 1e-9);
  EXPECT_NEAR(at(0.75)->yaw(), M_PI / 4, 1e-9);  // halfway round the turn
  EXPECT_NEAR(at(0.75)->velocity.y(), 10.0, 1e-9);
  EXPECT_NEAR(at(1.0)->center.y(), 5.0, 1e-9);
  EXPECT_FALSE(at(-0.1)) << "not there before its first annotation";
  EXPECT_FALSE(at(1.1)) << "nor after its last";
  // The shorter way round: from 170 to -170 degrees through 180, not through 0.
  const LoggedTrack turning = track("t", {{0.0, carAt(0, 0, 3.0)}, {0.5, carAt(0, 0, -3.0)}});
  EXPECT_NEAR(std::abs(LoggedTracks::boxAt(turning, 0.25)->yaw()), M_PI, 1e-6);
  // Annotated once: there for a quarter second either side, standing.
  const LoggedTrack once = track("o", {{1.0, carAt(0, 0, 0)}});
  EXPECT_TRUE(LoggedTracks::boxAt(once, 1.2));
  EXPECT_FALSE(LoggedTracks::boxAt(once, 1.3));
  EXPECT_NEAR(LoggedTracks::boxAt(once, 1.0)->velocity.norm(), 0.0, 1e-12);
}

TEST(LogReplay, TheBackendMovesTheAgentsWhateverTheEgoDoes) {
  const LoggedTracks tracks({track("car", {{0.0, carAt(0, 0, 0)}, {2.0, carAt(20, 0, 0)}}),
                             track("late", {{1.0, carAt(50, 0, 0)}, {2.0, carAt(50, 0, 0)}})});
  TrafficContext context;
  context.tracks = &tracks;
  context.log_start_s = 0.5;
  BicycleState ego;
  ego.x = -30;
  context.ego_start = ego;
  auto traffic = makeTrafficBackend("log_replay", context);
  EXPECT_EQ(traffic->name(), "log_replay");
  EXPECT_DOUBLE_EQ(traffic->start().x, -30.0);  // the ego's logged start
  ASSERT_EQ(traffic->shapes().size(), 1u);
  EXPECT_NEAR(traffic->shapes()[0].body.center.x(), 5.0, 1e-9);  // the log's t = 0.5
  BicycleState anywhere;
  anywhere.x = 100;  // the ego's pose changes nothing
  for (int k = 0; k < 5; ++k) {
    traffic->beginStep(k);
    traffic->finishStep(k, anywhere);
  }
  ASSERT_EQ(traffic->shapes().size(), 2u) << "the late agent appears at its first annotation";
  EXPECT_NEAR(traffic->shapes()[0].body.center.x(), 10.0, 1e-9);
  EXPECT_TRUE(traffic->signalsAhead().empty());
  OCCLOOP_EXPECT_THROW_WITH(makeTrafficBackend("log_replay", {}), std::invalid_argument, "log_replay", "logged scene");
}

TEST(LogReplay, TracksOfARealKeyFrame) {
  const auto root = testing::fixture("nuscenes-1frame");
  if (!root) GTEST_SKIP() << testing::fixtureMissingMessage("nuscenes-1frame");
  const auto ds = nuscenes::Dataset::load(*root, "v1.0-mini");
  const auto& scene = ds.tables().scene.front();
  const LoggedTracks tracks(ds, scene);
  const auto sample = ds.samplesOf(scene).front();
  EXPECT_EQ(tracks.tracks().size(), ds.annotationsOf(*sample).size());  // one key frame: one pose each
  EXPECT_EQ(tracks.shapesAt(0.0).size(), tracks.tracks().size());
  EXPECT_TRUE(tracks.shapesAt(1.0).empty());
}

}  // namespace
}  // namespace occloop
