#include "sim/world/voxelizer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/classes/class_tables.hpp"

namespace occloop {
namespace {

// A 0.5 m grid of 8 x 8 x 8 voxels from (0, 0, 0): voxel i spans [0.5 i, 0.5 i + 0.5).
VoxelGridSpec smallGrid() {
  VoxelGridSpec s;
  s.name = "test";
  s.min = Eigen::Vector3d::Zero();
  s.voxel_size = Eigen::Vector3d::Constant(0.5);
  s.dims = Eigen::Vector3i::Constant(8);
  return s;
}

WorldPart part(const Eigen::Vector3d& center, const Eigen::Vector3d& size, double yaw = 0.0) {
  WorldPart p;
  p.box.center = center;
  p.box.size = size;
  p.box.rotation = quaternionFromYaw(yaw);
  p.label = openocc::kConstructionVehicle;
  return p;
}

TEST(OverlapVoxelizer, AThinBarBetweenVoxelCentresMarksBothLayers) {
  // A boom 1.3-1.7 m up and 0.2 m wide: no voxel centre (z 1.25, 1.75; y 1.25, 1.75) lies inside
  // it, yet it overlaps layers 2 and 3 and rows 2 and 3 (y 1.4-1.6).
  const WorldPart boom = part({2.0, 1.5, 1.5}, {3.0, 0.2, 0.4});
  const VoxelGridSpec spec = smallGrid();
  const std::vector<std::int64_t> marked = overlappedVoxels(boom, SE3(), spec);
  std::vector<std::int64_t> expected;
  for (int z : {2, 3}) {
    for (int y : {2, 3}) {
      for (int x = 1; x <= 6; ++x) expected.push_back(spec.flatIndex(x, y, z));  // x 0.5-3.5
    }
  }
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(marked, expected);
  OccupancyVolume v(spec, VolumeFrame::Ego, ClassScheme::OpenOcc);
  voxelizeParts({boom}, SE3(), Eigen::Vector2f::Zero(), v);
  EXPECT_EQ(v.label(3, 2, 2), openocc::kConstructionVehicle);
  EXPECT_EQ(v.label(3, 3, 3), openocc::kConstructionVehicle);
  EXPECT_EQ(v.numOccupied(), 24);
}

TEST(OverlapVoxelizer, TouchingAFaceMarksNothing) {
  const VoxelGridSpec spec = smallGrid();
  // Exactly voxels x 2-3, y 2-3, z 0-1: their neighbours share faces (and edges) only.
  const WorldPart cube = part({1.5, 1.5, 0.5}, {1.0, 1.0, 1.0});
  EXPECT_EQ(overlappedVoxels(cube, SE3(), spec).size(), 8u);
  EXPECT_EQ(overlappedVoxels(cube, SE3(), spec, /*separating_axes_only=*/true).size(), 8u);
  // The same box through a transform whose rounding moves the faces by ~1e-16 m.
  const SE3 there(quaternionFromYaw(0.3), Eigen::Vector3d(1234.567, -89.1, 0.0));
  WorldPart moved = cube;
  moved.box = cube.box.transformed(there);
  EXPECT_EQ(overlappedVoxels(moved, there.inverse(), spec).size(), 8u);
  // A box of no height (a plane) has no volume to overlap.
  EXPECT_TRUE(overlappedVoxels(part({2, 2, 1.0}, {2, 2, 0.0}), SE3(), spec).empty());
}

TEST(OverlapVoxelizer, RotatedBoxesMarkEveryVoxelTheyCut) {
  const VoxelGridSpec spec = smallGrid();
  // A 2 m square turned by 45 degrees about (2, 2): its corners reach 1.414 m along the axes.
  const WorldPart diamond = part({2.0, 2.0, 0.25}, {2.0, 2.0, 0.5}, M_PI / 4);
  const auto marked = overlappedVoxels(diamond, SE3(), spec);
  // The voxel at x 3.0-3.5, y 1.5-2.0 holds the corner (3.414, 2.0)'s neighbourhood: marked;
  // the voxel at x 3.0-3.5, y 3.0-3.5 lies beyond the edge x + y = 2 + 2 + 1.414: free.
  const auto has = [&](int x, int y) { return std::binary_search(marked.begin(), marked.end(), spec.flatIndex(x, y, 0)); };
  EXPECT_TRUE(has(6, 3));
  EXPECT_TRUE(has(6, 4));
  EXPECT_FALSE(has(6, 6));
  EXPECT_FALSE(has(7, 3));  // x 3.5-4.0: past the corner
  EXPECT_TRUE(has(3, 3));   // the centre
  // Every voxel whose centre is inside is among them (overlap includes the centre test).
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      if (diamond.box.contains(spec.centerOf({x, y, 0}))) {
        EXPECT_TRUE(has(x, y)) << x << "," << y;
      }
    }
  }
}

// The upright fast path and the general separating-axis test agree on random boxes (yawed,
// hollow or solid, reaching out of the grid), and tilted boxes take the general test.
TEST(OverlapVoxelizer, RowsOfAnUprightBoxEqualTheSeparatingAxisTest) {
  const VoxelGridSpec spec = smallGrid();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> pos(-1.0, 5.0), size(0.05, 3.0), yaw(-M_PI, M_PI);
  int nonempty = 0;
  for (int k = 0; k < 300; ++k) {
    WorldPart p = part({pos(rng), pos(rng), pos(rng)}, {size(rng), size(rng), size(rng)}, yaw(rng));
    if (k % 3 == 0) p.shell = 0.4f;
    const auto rows = overlappedVoxels(p, SE3(), spec);
    EXPECT_EQ(rows, overlappedVoxels(p, SE3(), spec, true)) << "box " << k;
    nonempty += !rows.empty();
  }
  EXPECT_GT(nonempty, 150);
  // A box pitched by 30 degrees: the voxels it overlaps include every voxel its centre-line
  // passes through, and none far below it.
  WorldPart pitched = part({2.0, 2.0, 2.0}, {3.0, 0.4, 0.4});
  pitched.box.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitY()));
  const auto marked = overlappedVoxels(pitched, SE3(), spec);
  for (double s = -1.4; s <= 1.4; s += 0.1) {
    const Eigen::Vector3d p = pitched.box.center + pitched.box.rotation * Eigen::Vector3d(s, 0, 0);
    EXPECT_TRUE(std::binary_search(marked.begin(), marked.end(), spec.flatIndex(spec.floorIndex(p).x(), spec.floorIndex(p).y(), spec.floorIndex(p).z())));
  }
  EXPECT_FALSE(std::binary_search(marked.begin(), marked.end(), spec.flatIndex(4, 4, 0)));
}

TEST(OverlapVoxelizer, AShellMarksItsWallsAndLeavesItsHollowFree) {
  const VoxelGridSpec spec = smallGrid();
  WorldPart building = part({2.0, 2.0, 2.0}, {4.0, 4.0, 4.0});  // exactly the grid's 8^3 voxels
  building.shell = 1.0f;
  const auto marked = overlappedVoxels(building, SE3(), spec);
  // The hollow spans 1-3 m on every axis: voxels 2-5 are inside it, the rest are wall.
  EXPECT_EQ(marked.size(), 512u - 64u);
  building.shell = 0.9f;  // the hollow 0.9-3.1 m: voxels 2-5 still inside, 1 and 6 cut by walls
  EXPECT_EQ(overlappedVoxels(building, SE3(), spec).size(), 512u - 64u);
  building.shell = 1.1f;  // hollow 1.1-2.9 m: only voxels 3-4 wholly inside
  EXPECT_EQ(overlappedVoxels(building, SE3(), spec).size(), 512u - 8u);
}

// A shell's hollow on random yawed boxes: its walls are the voxels the solid box overlaps but
// for those whose 8 corners all lie inside the hollow (the voxelizer's centre bounds decide most
// voxels without the corners and must agree with them everywhere).
TEST(OverlapVoxelizer, AShellsHollowIsEveryVoxelWhoseCornersLieInside) {
  VoxelGridSpec spec = smallGrid();
  spec.dims = Eigen::Vector3i(24, 24, 12);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(3.0, 9.0), size(2.5, 8.0), yaw(-M_PI, M_PI), shell(0.2, 1.2);
  std::size_t hollow_voxels = 0;
  for (int k = 0; k < 60; ++k) {
    WorldPart solid = part({pos(rng), pos(rng), 0.5 * pos(rng)}, {size(rng), size(rng), size(rng)}, k % 4 ? yaw(rng) : 0.0);
    WorldPart building = solid;
    building.shell = static_cast<float>(k % 5 ? shell(rng) : 0.5);
    const Eigen::Vector3d inner = 0.5 * solid.box.size - Eigen::Vector3d::Constant(building.shell);
    const Eigen::Matrix3d axes = solid.box.rotation.toRotationMatrix();
    const auto inHollow = [&](std::int64_t flat) {
      const Eigen::Vector3i i = spec.unflatten(flat);
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d lo = spec.min + i.cast<double>().cwiseProduct(spec.voxel_size);
        const Eigen::Vector3d p(lo.x() + ((corner & 1) ? spec.voxel_size.x() : 0.0), lo.y() + ((corner & 2) ? spec.voxel_size.y() : 0.0),
                                lo.z() + ((corner & 4) ? spec.voxel_size.z() : 0.0));
        if (((axes.transpose() * (p - solid.box.center)).cwiseAbs() - inner).maxCoeff() > 0) return false;
      }
      return true;
    };
    std::vector<std::int64_t> walls;
    for (const std::int64_t flat : overlappedVoxels(solid, SE3(), spec)) {
      if (inHollow(flat)) {
        ++hollow_voxels;
      } else {
        walls.push_back(flat);
      }
    }
    EXPECT_EQ(overlappedVoxels(building, SE3(), spec), walls) << "box " << k;
    EXPECT_EQ(overlappedVoxels(building, SE3(), spec, /*separating_axes_only=*/true), walls) << "box " << k;
  }
  EXPECT_GT(hollow_voxels, 5000u);  // the hollows are there to be left out
}

// The ground of a volume turned about z alone takes, in every column, the label of the raster
// cell under world_from_volume * (column centre at height 0). On a raster of 0.25 m cells (half a
// voxel) with a pattern of three labels, column centres at a pose on the 0.125 m lattice fall on
// cell edges, where a coordinate one ulp off would take the neighbouring cell's label.
TEST(OverlapVoxelizer, TheGroundOfALevelVolumeIsTheCellUnderEveryColumnCentre) {
  World world{GroundMap({-20, -20}, {20, 20}, 0.25, openocc::kTerrain), {}, {}, {}, {}};
  const std::uint8_t pattern[3] = {openocc::kDriveableSurface, openocc::kSidewalk, openocc::kTerrain};
  for (int j = 0; j < world.ground.ny(); ++j) {
    for (int i = 0; i < world.ground.nx(); ++i) {
      const Eigen::Vector2d c(-20 + (i + 0.5) * 0.25, -20 + (j + 0.5) * 0.25);
      const Eigen::Vector2d h(0.1, 0.1);
      world.ground.fillPolygon({c - h, {c.x() + 0.1, c.y() - 0.1}, c + h, {c.x() - 0.1, c.y() + 0.1}}, pattern[(i + 2 * j) % 3]);
    }
  }
  VoxelizeRequest r;
  r.spec = smallGrid();
  r.spec.min = Eigen::Vector3d(-10, -10, -1);
  r.spec.dims = Eigen::Vector3i(40, 40, 4);
  r.with_flow = false;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> offset(-3.0, 3.0), yaw(-M_PI, M_PI);
  std::vector<std::pair<double, Eigen::Vector2d>> poses;
  for (const double a : {0.0, M_PI / 2, -M_PI / 2, M_PI, M_PI / 4, 0.3}) {
    for (const Eigen::Vector2d& t : {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.125, 0.375), Eigen::Vector2d(3.25, -1.75)}) {
      poses.emplace_back(a, t);
    }
  }
  for (int k = 0; k < 10; ++k) poses.emplace_back(yaw(rng), Eigen::Vector2d(offset(rng), offset(rng)));
  for (const auto& [a, t] : poses) {
    r.world_from_volume = SE3(quaternionFromYaw(a), Eigen::Vector3d(t.x(), t.y(), 0.0));
    const OccupancyVolume v = voxelize(world, {}, r);
    int mismatches = 0;
    for (int y = 0; y < 40; ++y) {
      for (int x = 0; x < 40; ++x) {
        const Eigen::Vector3d c = r.spec.centerOf({x, y, 0});
        const Eigen::Vector3d g = r.world_from_volume * Eigen::Vector3d(c.x(), c.y(), 0.0);
        mismatches += v.label(x, y, 2) != world.ground.at(g.x(), g.y());
      }
    }
    EXPECT_EQ(mismatches, 0) << "yaw " << a << " at " << t.transpose();
  }
}

}  // namespace
}  // namespace occloop
