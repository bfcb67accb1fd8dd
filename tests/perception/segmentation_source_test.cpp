// gt_segmentation_occupancy: the vehicle and pedestrian voxels of the exact occupancy in the ego's
// height band, projected to BEV and moved by their flow.

#include <gtest/gtest.h>

#include "core/classes/class_tables.hpp"
#include "perception/sources/perception_source.hpp"

namespace occloop {
namespace {

TEST(GtSegmentationOccupancy, ProjectsVehicleVoxelsInTheBandAndMovesThemByFlow) {
  registerBuiltinPerceptionSources();
  const VoxelGridSpec spec = VoxelGridSpec::fromRange({-20, -20, -1}, {20, 20, 5}, {0.5, 0.5, 0.5});
  OccupancyVolume v(spec, VolumeFrame::Ego, ClassScheme::OpenOcc);
  auto& flow = v.enableFlow();
  const auto put = [&](double x, double y, double z, std::uint8_t label, float vx) {
    const Eigen::Vector3i i = *spec.indexOf({x, y, z});
    v.setLabel(i.x(), i.y(), i.z(), label);
    flow[spec.flatIndex(i.x(), i.y(), i.z())] = Eigen::Vector2f(vx, 0.f);
  };
  put(10.25, 0.25, 0.75, openocc::kCar, 2.f);         // a car voxel, 2 m/s forward
  put(5.25, 5.25, 3.25, openocc::kTruck, 0.f);        // a load 3 m up: above the ego's band
  put(-5.25, 3.25, 0.75, openocc::kManmade, 0.f);     // not a vehicle or pedestrian
  put(0.25, -8.25, 1.25, openocc::kPedestrian, 0.f);  // a pedestrian
  Observation o;
  o.sample_token = "t";
  o.gt_occupancy = v;
  const auto source = makePerceptionSource("gt_segmentation_occupancy");
  const SceneEstimate e = source->estimate(o);
  ASSERT_TRUE(e.segmentation);
  const BevSegmentation& seg = *e.segmentation;
  const auto cells = static_cast<std::size_t>(seg.grid.numCells());
  const auto at = [&](int k, double x, double y) {
    const auto c = seg.grid.cellOf({x, y});
    return seg.obstacle[k * cells + seg.grid.flatIndex(c->x(), c->y())] > 0.5f;
  };
  EXPECT_TRUE(at(0, 10.25, 0.25));
  EXPECT_TRUE(at(2, 12.25, 0.25));  // t = 1 s: moved 2 m
  EXPECT_FALSE(at(2, 10.25, 0.25));
  EXPECT_TRUE(at(0, 0.25, -8.25));
  EXPECT_FALSE(at(0, 5.25, 5.25));
  EXPECT_FALSE(at(0, -5.25, 3.25));
  int set = 0;
  for (std::size_t c = 0; c < cells; ++c) set += seg.obstacle[c] > 0.5f;
  EXPECT_EQ(set, 2);  // the car and the pedestrian, at step 0
  Observation none;
  EXPECT_THROW(source->estimate(none), std::invalid_argument);
}

}  // namespace
}  // namespace occloop
