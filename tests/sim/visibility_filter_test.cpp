#include <gtest/gtest.h>

#include "core/classes/class_tables.hpp"
#include "sim/sensors/visibility_filter.hpp"
#include "sim/world/voxelizer.hpp"
#include "tests/support/test_support.hpp"

namespace occloop {
namespace {

// A world with a 4 m high wall across the road 10 m ahead of the ego.
World walledWorld() {
  World w;
  w.ground = GroundMap({-100, -100}, {100, 100}, 0.5, openocc::kDriveableSurface);
  WorldObject wall;
  wall.id = "wall";
  wall.category = "static.manmade";
  WorldPart p;
  p.box.center = {10, 0, 2};
  p.box.size = {0.5, 20, 4};
  p.label = openocc::kManmade;
  wall.parts.push_back(p);
  w.objects.push_back(wall);
  return w;
}

ActorShape car(const std::string& id, double x, double y) {
  ActorState a;
  a.id = id;
  a.vehicle_class = "passenger";
  a.center = {x, y, 0};
  a.length = 4.5;
  a.width = 1.9;
  a.height = 1.6;
  return actorShape(a);
}

SensorRig rig() { return SensorRig::load(testing::projectRoot() / "configs/sensors/nuscenes_rig.yaml"); }

Observation observationOf(const std::vector<ActorShape>& shapes) {
  Observation o;
  o.sample_token = "visibility-test/0";
  for (const auto& s : shapes) o.gt_boxes.push_back(s.body);  // the ego at the world's origin
  return o;
}

TEST(VisibilityFilter, DropsTheBoxBehindTheWallAndKeepsTheOneInView) {
  const World world = walledWorld();
  const std::vector<ActorShape> shapes = {car("hidden", 20, 0), car("seen", 0, 12)};
  VisibilityParams p;
  p.boxes = true;
  const VisibilityFilter filter(world, rig(), p);
  Observation o = observationOf(shapes);
  const VisibilityStats st = filter.apply(o, shapes);
  ASSERT_EQ(o.gt_boxes.size(), 1u);
  EXPECT_NEAR(o.gt_boxes[0].center.y(), 12.0, 1e-9);
  EXPECT_EQ(st.boxes_dropped, 1);
  EXPECT_GT(st.lidar_points, 10000);

  // Without the wall both cars return points.
  World no_wall = walledWorld();
  no_wall.objects.clear();
  const VisibilityFilter open(no_wall, rig(), p);
  Observation both = observationOf(shapes);
  EXPECT_EQ(open.apply(both, shapes).boxes_dropped, 0);
  EXPECT_EQ(both.gt_boxes.size(), 2u);

  // The same token draws the same sweep.
  Observation again = observationOf(shapes);
  EXPECT_EQ(filter.apply(again, shapes).lidar_points, st.lidar_points);
}

TEST(VisibilityFilter, FreesTheOccupancyNoCameraSees) {
  // 0.5 m voxels, 60 m x 40 m x 6 m in the ego frame: a wall at x = 10 and a block behind it.
  const VoxelGridSpec spec = VoxelGridSpec::fromRange({-20, -20, 0}, {40, 20, 6}, {0.5, 0.5, 0.5});
  OccupancyVolume v(spec, VolumeFrame::Ego, ClassScheme::OpenOcc);
  auto fill = [&](Eigen::Vector3d lo, Eigen::Vector3d hi, std::uint8_t label) {
    for (int z = 0; z < spec.dims.z(); ++z)
      for (int y = 0; y < spec.dims.y(); ++y)
        for (int x = 0; x < spec.dims.x(); ++x) {
          const Eigen::Vector3d c = spec.centerOf({x, y, z});
          if ((c.array() > lo.array()).all() && (c.array() < hi.array()).all()) v.setLabel(x, y, z, label);
        }
  };
  fill({10, -10, 0}, {10.5, 10, 4}, openocc::kManmade);  // one voxel thick
  fill({15, -1, 0}, {17, 1, 2}, openocc::kCar);            // behind the wall
  fill({0, 10, 0}, {2, 12, 2}, openocc::kCar);             // beside the ego, in view
  const std::int64_t wall = 40 * 8, hidden = 4 * 4 * 4, beside = 4 * 4 * 4;
  ASSERT_EQ(v.numOccupied(), wall + hidden + beside);

  VisibilityParams p;
  p.occupancy = true;
  const World world = walledWorld();
  const VisibilityFilter filter(world, rig(), p);
  Observation o;
  o.gt_occupancy = v;
  const VisibilityStats st = filter.apply(o, {});
  const OccupancyVolume& out = *o.gt_occupancy;
  ASSERT_TRUE(out.hasCameraMask());
  const auto labelAt = [&](double x, double y, double z) {
    const Eigen::Vector3i i = *spec.indexOf({x, y, z});
    return out.label(i.x(), i.y(), i.z());
  };
  EXPECT_EQ(labelAt(16, 0, 1), out.freeLabel());       // hidden: freed
  EXPECT_EQ(labelAt(10.25, 0, 1), openocc::kManmade);  // the wall's face stays
  EXPECT_EQ(labelAt(1, 10.25, 1), openocc::kCar);      // the near face of the block beside the ego
  EXPECT_GE(st.voxels_freed, hidden);                  // and some of the far side of what is seen
  EXPECT_EQ(out.numOccupied() + st.voxels_freed, wall + hidden + beside);
}

// At the object level a car the cameras see a face of keeps every voxel (at the voxel level only
// its seen faces stay), and a car behind the wall goes entirely at both levels.
TEST(VisibilityFilter, ObjectLevelKeepsASeenCarWholeAndDropsAnUnseenOne) {
  const World world = walledWorld();
  const std::vector<ActorShape> shapes = {car("hidden", 20, 0), car("seen", 6, 8)};
  VoxelizeRequest r;
  r.spec = VoxelGridSpec::preset("occ3d");
  const OccupancyVolume exact = voxelize(world, shapes, r);
  const auto carVoxels = [&](const ActorShape& s) {
    std::vector<std::int64_t> all;
    for (const auto& part : s.parts) {
      const auto v = overlappedVoxels(part, SE3(), r.spec);
      all.insert(all.end(), v.begin(), v.end());
    }
    return all;
  };
  const auto kept = [&](const OccupancyVolume& v, const ActorShape& s) {
    int n = 0;
    for (const std::int64_t i : carVoxels(s)) n += v.labels()[i] == openocc::kCar;
    return n;
  };
  const int whole = kept(exact, shapes[1]);
  ASSERT_GT(whole, 50);
  ASSERT_GT(kept(exact, shapes[0]), 50);
  const auto filtered = [&](const std::string& level) {
    VisibilityParams p;
    p.occupancy = true;
    p.occupancy_level = level;
    const VisibilityFilter filter(world, rig(), p);
    Observation o;
    o.gt_occupancy = exact;
    filter.apply(o, shapes);
    return *o.gt_occupancy;
  };
  const OccupancyVolume by_voxel = filtered("voxel"), by_object = filtered("object");
  EXPECT_GT(kept(by_voxel, shapes[1]), 0);
  EXPECT_LT(kept(by_voxel, shapes[1]), whole);  // its far side is not seen
  EXPECT_EQ(kept(by_object, shapes[1]), whole);
  EXPECT_EQ(kept(by_voxel, shapes[0]), 0);
  EXPECT_EQ(kept(by_object, shapes[0]), 0);
  // The wall is an object too: seen, it stays whole, its back face included.
  EXPECT_GT(by_object.numOccupied(), by_voxel.numOccupied());
}

TEST(VisibilityFilter, RejectsSettingsOutsideTheirDomain) {
  const World world = walledWorld();
  VisibilityParams p;
  p.pixel_stride = 0;
  EXPECT_THROW(VisibilityFilter(world, rig(), p), std::invalid_argument);
  p = {};
  p.min_lidar_points = 0;
  EXPECT_THROW(VisibilityFilter(world, rig(), p), std::invalid_argument);
  p = {};
  p.occupancy_level = "pixel";
  OCCLOOP_EXPECT_THROW_WITH(VisibilityFilter(world, rig(), p), std::invalid_argument, "pixel", "voxel, object");
}

}  // namespace
}  // namespace occloop
