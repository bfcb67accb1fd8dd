#include "sim/world/world.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/classes/class_tables.hpp"
#include "sim/traffic/scenario_generation.hpp"
#include "sim/world/actor_shapes.hpp"
#include "sim/world/voxelizer.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

class WorldTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir();
    NetGenerationParams p;
    p.grid_number = 3;
    p.grid_length = 150;
    generateNet(p, *dir_ / "grid.net.xml");
    net_ = new SumoNet(SumoNet::load(*dir_ / "grid.net.xml"));
  }
  static void TearDownTestSuite() {
    delete net_;
    delete dir_;
  }
  static testing::TempDir* dir_;
  static SumoNet* net_;
};
testing::TempDir* WorldTest::dir_ = nullptr;
SumoNet* WorldTest::net_ = nullptr;

TEST_F(WorldTest, NetGeometryIsRead) {
  const SumoEdge* e = net_->edge("A0A1");
  ASSERT_NE(e, nullptr);
  ASSERT_EQ(e->lanes.size(), 3u);  // sidewalk + 2 lanes
  EXPECT_TRUE(e->lanes[0].pedestrian_only);
  EXPECT_DOUBLE_EQ(e->lanes[0].width, 2.0);
  EXPECT_DOUBLE_EQ(e->lanes[1].width, 3.2);
  EXPECT_GT(e->lanes[1].length(), 100.0);
  ASSERT_NE(net_->junction("B1"), nullptr);
  EXPECT_NEAR(net_->junction("B1")->position.x(), 150.0, 1e-9);
  EXPECT_GE(net_->max.x(), 300.0);
  OCCLOOP_EXPECT_THROW_WITH(SumoNet::load(*dir_ / "none.net.xml"), std::runtime_error, "SUMO net not found",
                            "none.net.xml");
  testing::writeText(*dir_ / "broken.net.xml", "<net><edge id='x'><lane id='x_0' shape='1,2 3'/></edge></net>");
  OCCLOOP_EXPECT_THROW_WITH(SumoNet::load(*dir_ / "broken.net.xml"), std::runtime_error, "broken.net.xml",
                            "lane x_0", "malformed shape point '3'");
}

TEST_F(WorldTest, GroundClassesFollowTheNet) {
  const World w = buildWorld(*net_, WorldParams{});
  const SumoEdge* e = net_->edge("A0A1");
  const Eigen::Vector2d lane = 0.5 * (e->lanes[1].shape.front() + e->lanes[1].shape.back());
  const Eigen::Vector2d walk = 0.5 * (e->lanes[0].shape.front() + e->lanes[0].shape.back());
  EXPECT_EQ(w.ground.at(lane.x(), lane.y()), openocc::kDriveableSurface);
  EXPECT_EQ(w.ground.at(walk.x(), walk.y()), openocc::kSidewalk);
  EXPECT_EQ(w.ground.at(75, 75), openocc::kTerrain);   // inside a block
  EXPECT_EQ(w.ground.at(150, 150), openocc::kDriveableSurface);  // a junction
  EXPECT_FALSE(w.lane_dividers.empty());
}

TEST_F(WorldTest, PlacementIsSeededAndKeepsBuildingsOffTheRoad) {
  WorldParams p;
  const World a = buildWorld(*net_, p), b = buildWorld(*net_, p);
  p.seed = 2;
  const World c = buildWorld(*net_, p);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].parts.front().box.center, b.objects[i].parts.front().box.center);
  }
  const bool same_as_other_seed = a.objects.size() == c.objects.size() &&
                                  a.objects.front().parts.front().box.center == c.objects.front().parts.front().box.center;
  EXPECT_FALSE(same_as_other_seed);
  std::map<std::string, int> kinds;
  for (const auto& o : a.objects) {
    ++kinds[o.category];
    if (o.category != "static.manmade" || o.parts.size() != 1) continue;  // buildings
    const auto corners = o.parts[0].box.bevCorners();
    for (int k = 0; k < 4; ++k) EXPECT_EQ(a.ground.at(corners(0, k), corners(1, k)), openocc::kTerrain) << o.id;
  }
  EXPECT_GT(kinds["static.manmade"], 20);
  EXPECT_GT(kinds["static.vegetation"], 10);
  EXPECT_GT(kinds["movable_object.trafficcone"] + kinds["movable_object.barrier"], 0);
  // Some tree canopy overhangs a driveable cell.
  int overhanging = 0;
  for (const auto& o : a.objects) {
    if (o.category != "static.vegetation") continue;
    const auto crown = o.parts[1].box.bevCorners();
    for (int k = 0; k < 4; ++k) overhanging += a.ground.isDrivable(crown(0, k), crown(1, k));
  }
  EXPECT_GT(overhanging, 0);
}

// Cells of driveable ground under the parts of an object that start at the ground.
int drivableCellsUnder(const World& w, const WorldObject& o) {
  int n = 0;
  for (const auto& p : o.parts) {
    if (p.box.center.z() - 0.5 * p.box.height() > 0.1) continue;  // a canopy or an arm may hang over a road
    const auto c = p.box.bevCorners();
    for (int k = 0; k < 4; ++k) n += w.ground.isDrivable(c(0, k), c(1, k));
    n += w.ground.isDrivable(p.box.center.x(), p.box.center.y());
  }
  return n;
}

// No building, tree, pole or sign stands on a road, on the generated grid and on real nets (a
// motorway interchange whose roads cross in a flat world, and a city).
TEST_F(WorldTest, NoRoadsideObjectStandsOnARoad) {
  std::vector<SumoNet> nets = {*net_};
  for (const char* f : {"/usr/share/sumo/tools/game/A10KW/osm.net.xml", "/usr/share/sumo/tools/game/bs3d/bs.net.xml"}) {
    if (std::filesystem::exists(f)) nets.push_back(SumoNet::load(f));
  }
  for (const SumoNet& net : nets) {
    const World w = buildWorld(net, WorldParams{});
    int roadside = 0;
    for (const auto& o : w.objects) {
      if (o.category != "static.manmade" && o.category != "static.vegetation") continue;
      ++roadside;
      EXPECT_EQ(drivableCellsUnder(w, o), 0) << o.id;
    }
    EXPECT_GT(roadside, 20);
  }
}

ActorState truckWithPipes() {
  ActorState a;
  a.id = "t1";
  a.type_id = "truck_pipes";
  a.vehicle_class = "truck";
  a.center = {50, 3, 0};
  a.yaw = 0.0;
  a.length = 11.0;
  a.width = 2.5;
  a.height = 3.0;
  a.speed = 4.0;
  return a;
}

TEST(ActorShapes, IrregularVehiclesStickOutOfTheirBodyBox) {
  const ActorShape s = actorShape(truckWithPipes());
  EXPECT_TRUE(s.irregular);
  EXPECT_EQ(s.category, "vehicle.truck");
  EXPECT_NEAR(s.full_extent.length(), 11.0, 1e-9);
  EXPECT_NEAR(s.body.length(), 8.0, 1e-9);
  EXPECT_NEAR(s.body.center.x(), 51.5, 1e-9);  // the body is the front 8 m
  const Eigen::Vector3d pipe_end(50 - 5.4, 3, 1.25);
  EXPECT_FALSE(s.body.contains(pipe_end));
  EXPECT_TRUE(s.full_extent.contains(pipe_end));
  EXPECT_EQ(s.annotation(AnnotationPolicy::Body).length(), s.body.length());
  EXPECT_EQ(annotationPolicyFromString("full_extent"), AnnotationPolicy::FullExtent);
  ActorState crane = truckWithPipes();
  crane.type_id = "construction_crane";
  const ActorShape c = actorShape(crane);
  EXPECT_TRUE(c.irregular);
  EXPECT_EQ(c.category, "vehicle.construction");
  ActorState car = truckWithPipes();
  car.type_id = "DEFAULT_VEHTYPE";
  car.vehicle_class = "passenger";
  EXPECT_FALSE(actorShape(car).irregular);
  EXPECT_EQ(actorShape(car).category, "vehicle.car");
}

TEST_F(WorldTest, OccupancyHoldsTheExactShapeAndTheBodyBoxMissesTheLoad) {
  const World w = buildWorld(*net_, WorldParams{});
  const ActorShape truck = actorShape(truckWithPipes());
  VoxelizeRequest r;
  r.spec = VoxelGridSpec::preset("occ3d");
  r.world_from_volume = SE3(Eigen::Quaterniond::Identity(), Eigen::Vector3d(50, 0, 0));  // ego at (50, 0)
  const OccupancyVolume v = voxelize(w, {truck}, r);
  // The pipes' voxels (2-5 m behind the body, 1.0-1.5 m up) are truck, with the truck's flow:
  // the voxels the body box does not overlap lie in the layers the pipes overlap (0.4 m voxels:
  // centres above 0.8 m and below 1.7 m).
  WorldPart body;
  body.box = truck.body;
  const auto body_voxels = overlappedVoxels(body, r.world_from_volume.inverse(), v.spec());
  int load_voxels = 0;
  for (int z = 0; z < 16; ++z) {
    for (int y = 0; y < 200; ++y) {
      for (int x = 0; x < 200; ++x) {
        const Eigen::Vector3d c = v.spec().centerOf({x, y, z});
        const Eigen::Vector3d world = r.world_from_volume * c;
        if (v.label(x, y, z) != openocc::kTruck) continue;
        if (!std::binary_search(body_voxels.begin(), body_voxels.end(), v.spec().flatIndex(x, y, z))) {
          ++load_voxels;
          EXPECT_GT(world.z(), 0.8);
          EXPECT_LT(world.z(), 1.7);
          EXPECT_NEAR(v.flow()[v.spec().flatIndex(x, y, z)].x(), 4.0f, 1e-5);
        }
      }
    }
  }
  EXPECT_GT(load_voxels, 5);
  // Background dominates the occupied voxels (OpenOcc: foreground is 5.33%).
  const auto counts = v.classCounts();
  std::int64_t fg = 0, bg = 0;
  for (int l = 0; l < 16; ++l) (openocc::isForeground(l) ? fg : bg) += counts[l];
  EXPECT_GT(bg, 10 * fg);
  EXPECT_GT(counts[openocc::kDriveableSurface], 1000);
  EXPECT_GT(counts[openocc::kManmade], 1000);
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

// A real city net shipped with sumo-tools (Braunschweig, from OpenStreetMap).
// The closed loop voxelizes into the previous step's volume: that must give exactly a fresh
// voxelization, whatever the volume held before.
TEST_F(WorldTest, VoxelizingIntoAUsedVolumeEqualsAFreshOne) {
  const World w = buildWorld(*net_, WorldParams{});
  const ActorShape truck = actorShape(truckWithPipes());
  VoxelizeRequest here, there;
  here.spec = there.spec = VoxelGridSpec::preset("openocc_v1");
  here.world_from_volume = SE3(quaternionFromYaw(0.4), Eigen::Vector3d(50, 0, 0));
  there.world_from_volume = SE3(quaternionFromYaw(-1.2), Eigen::Vector3d(120, 30, 0));
  OccupancyVolume used = voxelize(w, {truck}, there);
  used.enableCameraMask(1);
  const std::uint8_t* before = used.labels().data();
  voxelizeInto(w, {truck}, here, used);
  const OccupancyVolume fresh = voxelize(w, {truck}, here);
  EXPECT_EQ(used.labels().data(), before);  // the same buffer
  EXPECT_EQ(used.labels(), fresh.labels());
  ASSERT_TRUE(used.hasFlow());
  EXPECT_EQ(used.flow(), fresh.flow());
  EXPECT_FALSE(used.hasCameraMask());
  EXPECT_GT(fresh.numOccupied(), 1000);
  // Another grid: a new volume of that grid.
  VoxelizeRequest other = here;
  other.spec = VoxelGridSpec::preset("occ3d");
  voxelizeInto(w, {truck}, other, used);
  EXPECT_EQ(used.labels(), voxelize(w, {truck}, other).labels());
}

TEST(RealCityNet, BuildsAWorldAndRunsTraffic) {
  const std::filesystem::path net_file = "/usr/share/sumo/tools/game/bs3d/bs.net.xml";
  if (!std::filesystem::exists(net_file)) GTEST_SKIP() << net_file << " is absent (install sumo-tools)";
  const SumoNet net = SumoNet::load(net_file);
  EXPECT_GT(net.edges.size(), 100u);
  const World w = buildWorld(net, WorldParams{});
  const auto counts = w.ground.classCounts();
  EXPECT_GT(counts[openocc::kDriveableSurface], 10000);
  EXPECT_GT(w.objects.size(), 50u);
  testing::TempDir dir;
  TripGenerationParams trips;
  trips.end = 40;
  trips.pedestrians = false;
  const auto routes = generateRoutes(net_file, trips, dir / "bs");
  auto sim = TrafficSim::open({"", net_file, routes, {}});
  sim->stepUntil(30);
  const auto actors = sim->actors();
  EXPECT_FALSE(actors.empty());
  for (const auto& a : actors) {
    EXPECT_GE(a.center.x(), net.min.x() - 50);
    EXPECT_LE(a.center.x(), net.max.x() + 50);
  }
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

TEST(WalkersAndLots, NetsWithoutSidewalksGetScenarioWalkersAndLotsArePaved) {
  testing::TempDir dir;
  NetGenerationParams p;
  p.grid_number = 3;
  p.grid_length = 150;
  p.sidewalks = false;
  p.crossings = false;
  generateNet(p, dir / "bare.net.xml");
  WorldParams wp;
  wp.parking_lot_probability = 1.0;
  const World w = buildWorld(SumoNet::load(dir / "bare.net.xml"), wp);
  ASSERT_FALSE(w.walkers.empty());
  Eigen::Vector2d a, b, v;
  double yaw;
  const Walker& walker = w.walkers.front();
  walker.poseAt(0.0, a, yaw, v);
  walker.poseAt(1.0, b, yaw, v);
  EXPECT_NEAR((b - a).norm(), walker.speed, 1e-6);  // 1 s of walking, away from the turn points
  EXPECT_EQ(w.ground.at(a.x(), a.y()), openocc::kTerrain);  // on the verge, off the road
  EXPECT_GT(w.ground.classCounts()[openocc::kOtherFlat], 100);
  int parked = 0;
  for (const auto& o : w.objects) parked += o.attribute == "vehicle.parked";
  EXPECT_GT(parked, 5);
  // Trees, street-light poles and sign posts stand off the carriageway (no lane to stand on).
  int furniture = 0;
  for (const auto& o : w.objects) {
    if (o.id.rfind("tree", 0) != 0 && o.id.rfind("pole", 0) != 0 && o.id.rfind("sign", 0) != 0) continue;
    ++furniture;
    const Box3D& base = o.parts.front().box;  // trunk, pole or post
    EXPECT_FALSE(w.ground.isDrivable(base.center.x(), base.center.y())) << o.id;
  }
  EXPECT_GT(furniture, 10);
}

}  // namespace
}  // namespace occloop
