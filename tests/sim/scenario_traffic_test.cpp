// Traffic that is there: a scenario with random trips fills the net during a warm-up before the
// ego enters and adds seeded trips through the ego's route (and the opposite edges), so that its
// traffic meets the ego; both are defaults of loadScenario, reported in the resolved scenario.

#include <gtest/gtest.h>

#include <pugixml.hpp>
#include <set>
#include <sstream>

#include "core/config/yaml_config.hpp"
#include "sim/closedloop/closed_loop_runner.hpp"
#include "sim/closedloop/scenario.hpp"
#include "sim/traffic/scenario_generation.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

const std::string kTown =
    "net: {generate: {kind: grid, grid_number: 3, grid_length: 150, lanes: 2, sidewalks: false, crossings: false}}\n"
    "world: {construction_zones_per_km: 0, walkers_per_km: 0}\n"
    "seed: 11\nduration: 15\n"
    "random_trips: {end: 40, vehicle_period: 2.5, pedestrians: false, fringe_factor: 5}\n"
    "ego: {route: [A0B0, B0C0], lane: 0, position: 20, speed: 5}\n";

ScenarioConfig load(const testing::TempDir& dir, const std::string& name, const std::string& body) {
  testing::writeText(dir / (name + ".yaml"), "name: " + name + "\n" + body);
  return loadScenario(dir / (name + ".yaml"));
}

TEST(ScenarioTraffic, RandomTripsBringAWarmUpAndRouteTrafficByDefault) {
  testing::TempDir dir;
  const ScenarioConfig c = load(dir, "town", kTown);
  EXPECT_DOUBLE_EQ(c.warmupSeconds(), kDefaultTrafficWarmup);
  ASSERT_TRUE(c.route_traffic.has_value());
  EXPECT_GT(c.route_traffic->period, 0.0);
  const ScenarioConfig quiet = load(dir, "quiet", "net: {generate: {kind: grid}}\nego: {route: [A0B0]}\n");
  EXPECT_DOUBLE_EQ(quiet.warmupSeconds(), 0.0);
  EXPECT_FALSE(quiet.route_traffic.has_value());
  OCCLOOP_EXPECT_THROW_WITH(load(dir, "bad", "net: {generate: {kind: grid}}\nego: {route: [A0B0]}\nroute_traffic: {period: 2}\n"),
                            ConfigError, "bad.yaml", "route_traffic", "random_trips");
}

TEST(ScenarioTraffic, MergedRoutesKeepTheirOrderOfDepartureAndDefineEachTypeOnce) {
  testing::TempDir dir;
  testing::writeText(dir / "a.rou.xml",
                     "<routes>\n  <vTypeDistribution id=\"mix\"><vType id=\"car\"/></vTypeDistribution>\n"
                     "  <vehicle id=\"0\" depart=\"0.00\" type=\"mix\"><route edges=\"x\"/></vehicle>\n"
                     "  <vehicle id=\"1\" depart=\"4.00\" type=\"mix\"><route edges=\"x\"/></vehicle>\n</routes>\n");
  testing::writeText(dir / "b.rou.xml",
                     "<routes>\n  <vTypeDistribution id=\"mix\"><vType id=\"car\"/></vTypeDistribution>\n"
                     "  <vType id=\"bus\"/>\n"
                     "  <vehicle id=\"through0\" depart=\"2.00\" type=\"mix\"><route edges=\"y\"/></vehicle>\n"
                     "  <vehicle id=\"through1\" depart=\"4.00\" type=\"bus\"><route edges=\"y\"/></vehicle>\n</routes>\n");
  mergeRouteFiles(dir / "a.rou.xml", dir / "b.rou.xml");
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file((dir / "a.rou.xml").c_str()));
  std::vector<std::string> ids, elements;
  for (pugi::xml_node n : doc.document_element().children()) {
    elements.push_back(n.name());
    if (std::string(n.name()) == "vehicle") ids.push_back(n.attribute("id").value());
  }
  EXPECT_EQ(ids, (std::vector<std::string>{"0", "through0", "1", "through1"}));  // a tie keeps the first file's first
  EXPECT_EQ(elements, (std::vector<std::string>{"vTypeDistribution", "vType", "vehicle", "vehicle", "vehicle", "vehicle"}));
  OCCLOOP_EXPECT_THROW_WITH(mergeRouteFiles(dir / "a.rou.xml", dir / "missing.rou.xml"), std::runtime_error,
                            "missing.rou.xml");
}

TEST(ScenarioTraffic, RouteTrafficPassesThroughTheEgosRouteOrItsOncomingEdges) {
  testing::TempDir dir;
  const ScenarioConfig c = load(dir, "town", kTown);
  const BuiltScenario b = buildScenario(c, dir / "town.yaml", dir / "work");
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file((dir / "work" / "traffic.rou.xml").c_str()));
  const std::set<std::string> route = {"A0B0", "B0C0", "B0A0", "C0B0"};
  int through = 0;
  double last_depart = -1.0;
  for (pugi::xml_node v : doc.document_element().children("vehicle")) {
    const double depart = v.attribute("depart").as_double();
    EXPECT_GE(depart, last_depart);
    last_depart = depart;
    if (std::string(v.attribute("id").value()).rfind("through", 0) != 0) continue;
    ++through;
    std::istringstream edges(v.child("route").attribute("edges").value());
    bool meets = false;
    for (std::string e; edges >> e;) meets = meets || route.count(e);
    EXPECT_TRUE(meets) << v.attribute("id").value();
  }
  EXPECT_GT(through, 10);  // (40 + 60 s) / 3 s, less what randomTrips could not route
  EXPECT_GT(last_depart, 60.0);  // trips keep departing after the warm-up
}

// The same town with and without the warm-up and the route traffic: with them the ego drives
// among vehicles for most of the episode.
TEST(ScenarioTraffic, TheWarmUpAndRouteTrafficPutVehiclesNearTheEgo) {
  testing::TempDir dir;
  PipelineConfig p;
  p.source = "gt_boxes";
  p.rasterizer = "boxes";
  p.planner = (testing::projectRoot() / "configs/planners/constant_velocity.yaml").string();
  const PlanningStack stack(p);
  ClosedLoopParams params;
  params.end_on_collision = false;
  const auto share = [&](const std::string& name, const std::string& extra) {
    const ScenarioConfig c = load(dir, name, kTown + extra);
    const BuiltScenario b = buildScenario(c, dir / (name + ".yaml"), dir / ("work_" + name));
    return runEpisode(b, stack, params, ScoringConfig{}, ExpertRun{b.route_length, {}}).metrics.actor_share;
  };
  const double bare = share("bare", "warmup: 0\nroute_traffic: {period: 0}\n");
  const double filled = share("filled", "");
  EXPECT_GT(filled, 0.6);
  EXPECT_GT(filled, bare + 0.3) << "bare " << bare;
}

}  // namespace
}  // namespace occloop
