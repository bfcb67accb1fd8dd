#include "sim/traffic/traffic_sim.hpp"

#include <gtest/gtest.h>

#include <set>

#include "sim/traffic/scenario_generation.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

// A small seeded grid with vehicle and pedestrian routes, made once for the suite.
class TrafficSimTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    NetGenerationParams net;
    net.grid_number = 3;
    net.grid_length = 120;
    generateNet(net, *dir_ / "grid.net.xml");
    TripGenerationParams trips;
    trips.end = 60;
    trips.vehicle_period = 1.5;
    trips.pedestrian_period = 3.0;
    routes_ = new std::vector<std::filesystem::path>(generateRoutes(*dir_ / "grid.net.xml", trips, *dir_ / "grid"));
  }
  static void TearDownTestSuite() {
    delete routes_;
    delete dir_;
  }
  static SumoScenarioFiles files() { return {"", *dir_ / "grid.net.xml", *routes_, {}}; }
  static std::vector<ActorState> runTo(double t, std::uint64_t seed) {
    TrafficSimParams p;
    p.seed = seed;
    auto sim = TrafficSim::open(files(), p);
    sim->stepUntil(t);
    return sim->actors();
  }
  static testing::TempDir* dir_;
  static std::vector<std::filesystem::path>* routes_;
};
testing::TempDir* TrafficSimTest::dir_ = nullptr;
std::vector<std::filesystem::path>* TrafficSimTest::routes_ = nullptr;

TEST(SumoFrames, AnglesConvertToYaw) {
  EXPECT_NEAR(yawFromSumoAngle(0), M_PI / 2, 1e-12);   // north
  EXPECT_NEAR(yawFromSumoAngle(90), 0.0, 1e-12);       // east
  EXPECT_NEAR(yawFromSumoAngle(180), -M_PI / 2, 1e-12);
  EXPECT_NEAR(sumoAngleFromYaw(M_PI), 270.0, 1e-9);     // west
  EXPECT_NEAR(sumoAngleFromYaw(yawFromSumoAngle(33.0)), 33.0, 1e-9);
}

TEST_F(TrafficSimTest, RunsVehiclesAndPedestriansDeterministically) {
  ASSERT_EQ(routes_->size(), 3u);
  const auto a = runTo(30.0, 7);
  const auto b = runTo(30.0, 7);
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size(), b.size());
  int persons = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].center, b[i].center);
    EXPECT_EQ(a[i].speed, b[i].speed);
    persons += a[i].kind == ActorKind::Person;
    EXPECT_GT(a[i].length, 0.0);
    // The 3 x 3 grid of 120 m edges spans [0, 240] m.
    EXPECT_GT(a[i].center.x(), -20);
    EXPECT_LT(a[i].center.x(), 260);
  }
  EXPECT_GT(persons, 0);
  EXPECT_LT(persons, static_cast<int>(a.size()));
  // The vehicle mix shows up: more than one vehicle type.
  std::set<std::string> types;
  for (const auto& x : a) {
    if (x.kind == ActorKind::Vehicle) types.insert(x.type_id);
  }
  EXPECT_GE(types.size(), 2u);
}

TEST_F(TrafficSimTest, BodyCentreIsHalfALengthBehindTheFrontBumper) {
  auto sim = TrafficSim::open(files());
  sim->stepUntil(15.0);
  const auto actors = sim->actors();
  ASSERT_FALSE(actors.empty());
  EXPECT_NEAR(sim->time(), 15.0, 1e-6);
  for (const auto& a : actors) {
    EXPECT_NEAR((a.frontBumper() - a.center.head<2>()).norm(), 0.5 * a.length, 1e-9);
    EXPECT_TRUE(std::isfinite(a.yaw));
  }
  // A second simulation in the same process is refused.
  EXPECT_THROW(TrafficSim::open(files()), std::logic_error);
}

TEST_F(TrafficSimTest, EgoIsPlacedWhereItIsMovedAndCollisionsAreReported) {
  auto sim = TrafficSim::open(files());
  sim->stepUntil(20.0);
  auto actors = sim->actors();
  const auto victim = std::find_if(actors.begin(), actors.end(), [](const ActorState& a) {
    return a.kind == ActorKind::Vehicle && a.speed > 1.0;
  });
  ASSERT_NE(victim, actors.end());
  // Any edge will do for the ego's route: it is placed by moveVehicle from then on.
  sim->addEgo("ego", {sim->edgeIds().front()}, "ego");
  sim->step();
  const Eigen::Vector2d target(60.0, 0.0);
  sim->moveVehicle("ego", target, 0.0, 5.0);
  sim->step();
  const auto ego = sim->actor("ego");
  ASSERT_TRUE(ego);
  EXPECT_NEAR((ego->center.head<2>() - target).norm(), 0.0, 0.05);
  EXPECT_NEAR(ego->yaw, 0.0, 1e-6);
  // Put the ego onto a moving vehicle: SUMO reports the collision.
  const auto v = sim->actor(victim->id);
  ASSERT_TRUE(v);
  sim->moveVehicle("ego", v->center.head<2>() + 0.5 * v->speed * 0.1 * Eigen::Vector2d(std::cos(v->yaw), std::sin(v->yaw)),
                   v->yaw, 0.0);
  bool collided = false;
  for (int k = 0; k < 3 && !collided; ++k) {
    sim->step();
    for (const auto& c : sim->collisions()) collided = collided || c.collider == "ego" || c.victim == "ego";
  }
  EXPECT_TRUE(collided);
}

// A vehicle standing at the start of the ego's first edge keeps the ego from departing; taken
// out, the waiting ego can be added again under its id on another edge, and it departs.
TEST_F(TrafficSimTest, RemovedVehiclesLeaveAndTheirIdCanBeAddedAgain) {
  auto sim = TrafficSim::open(files());
  const std::vector<std::string> edges = sim->edgeIds();
  ASSERT_GE(edges.size(), 2u);
  // Lane 1: the rightmost lane a vehicle may use (lane 0 is the sidewalk), where the ego departs.
  sim->addVehicle({"blocker", "ego", {edges[0]}, sim->time(), 0.0, 0.0, 1});
  sim->step();
  ASSERT_TRUE(sim->actor("blocker"));
  sim->holdSpeed("blocker", 0.0);
  sim->addEgo("ego", {edges[0]}, "ego", /*external=*/false);
  for (int k = 0; k < 30; ++k) sim->step();
  EXPECT_FALSE(sim->actor("ego"));  // still waiting behind the blocker
  sim->removeVehicle("ego");
  sim->removeVehicle("blocker");
  sim->step();
  EXPECT_FALSE(sim->actor("blocker"));
  sim->addEgo("ego", {edges[1]}, "ego", /*external=*/false);
  sim->step();
  sim->step();
  const auto ego = sim->actor("ego");
  ASSERT_TRUE(ego);
  EXPECT_THROW(sim->removeVehicle("nobody"), std::runtime_error);
}

TEST(TrafficSimErrors, MissingAndMalformedFilesAreNamed) {
  testing::TempDir dir;
  OCCLOOP_EXPECT_THROW_WITH(TrafficSim::open({"", dir / "none.net.xml", {}, {}}), std::runtime_error,
                            "SUMO net not found", "none.net.xml");
  NetGenerationParams net;
  net.grid_number = 2;
  generateNet(net, dir / "g.net.xml");
  testing::writeText(dir / "bad.rou.xml", "<routes><vehicle id=\"a\" depart=\"0\"><route edges=\"nosuchedge\"/></vehicle>");
  OCCLOOP_EXPECT_THROW_WITH(TrafficSim::open({"", dir / "g.net.xml", {dir / "bad.rou.xml"}, {}}), std::runtime_error,
                            "SUMO could not load", "bad.rou.xml");
  // After a failed start another simulation may open.
  auto sim = TrafficSim::open({"", dir / "g.net.xml", {}, {}});
  sim->step();
  EXPECT_NEAR(sim->time(), 0.1, 1e-9);
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

TEST(NetKinds, SpiderAndRandomNetsRunTraffic) {
  for (const char* kind : {"spider", "rand"}) {
    testing::TempDir dir;
    NetGenerationParams p;
    p.kind = kind;
    p.spider_circles = 3;
    p.rand_iterations = 30;
    generateNet(p, dir / "n.net.xml");
    TripGenerationParams trips;
    trips.end = 30;
    const auto routes = generateRoutes(dir / "n.net.xml", trips, dir / "n");
    auto sim = TrafficSim::open({"", dir / "n.net.xml", routes, {}});
    sim->stepUntil(20);
    EXPECT_FALSE(sim->actors().empty()) << kind;
  }
}

}  // namespace
}  // namespace occloop
