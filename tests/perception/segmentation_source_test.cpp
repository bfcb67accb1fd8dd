// gt_segmentation_occupancy: the vehicle and pedestrian voxels of the exact occupancy in the ego's
// height band, projected to BEV and moved by their flow.

#include <gtest/gtest.h>

#include "core/classes/class_tables.hpp"
#include "core/formats/bev_segmentation_io.hpp"
#include "core/formats/npy.hpp"
#include "tests/support/test_support.hpp"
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

namespace occloop {
namespace {

// pred_segmentation: a model's 10 x 10 grid of 2 m cells in a frame turned 90 degrees from the ego
// (the LiDAR frame's x is the ego's -y) is read into the ego-frame planning grid; probabilities at
// the threshold or above count, the obstacle layer is the same at every step.
TEST(PredSegmentation, ReadsTheModelsGridIntoTheEgoFrame) {
  registerBuiltinPerceptionSources();
  testing::TempDir dir;
  BevSegmentationIndex index;
  index.grid.min_x = -10, index.grid.min_y = -10, index.grid.resolution = 2, index.grid.nx = 10, index.grid.ny = 10;
  index.layers = bevSegmentationLayers();
  const SE3 ego_from_frame(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ())), {0, 0, 0});
  index.samples["tok"] = {"scene-a", "scene-a/tok.npz", ego_from_frame};
  std::vector<float> zeros(100, 0.f), vehicle(100, 0.f), drivable(100, 0.9f);
  vehicle[5 * 10 + 8] = 0.6f;  // the frame's cell (x 6..8, y 0..2): ego x = -y, y = x -> around (-1, 7)
  NpzArchive npz;
  for (const auto& [name, values] : std::vector<std::pair<std::string, std::vector<float>>>{
           {"drivable_area", drivable}, {"lane_divider", zeros}, {"vehicle", vehicle}, {"pedestrian", zeros}}) {
    npz[name] = NpyArray::from<float>({10, 10}, values);
  }
  std::filesystem::create_directories(dir / "scene-a");
  writeNpz(dir / "scene-a" / "tok.npz", npz);
  writeBevSegmentationIndex(dir / "index.json", index);
  SourceOptions options;
  options.path = (dir / "index.json").string();
  options.score_threshold = 0.5;
  const auto source = makePerceptionSource("pred_segmentation", options);
  Observation o;
  o.sample_token = "tok";
  const SceneEstimate e = source->estimate(o);
  ASSERT_TRUE(e.segmentation);
  const BevSegmentation& seg = *e.segmentation;
  const auto cells = static_cast<std::size_t>(seg.grid.numCells());
  const auto at = [&](int k, double x, double y) {
    return seg.obstacle[k * cells + seg.grid.flatIndex(seg.grid.cellOf({x, y})->x(), seg.grid.cellOf({x, y})->y())];
  };
  EXPECT_EQ(at(0, -1.0, 7.0), 1.f);
  EXPECT_EQ(at(6, -1.0, 7.0), 1.f);  // the present held for every step
  EXPECT_EQ(at(0, 7.0, -1.0), 0.f);  // where it would be without the rotation
  EXPECT_EQ((*seg.drivable)[seg.grid.flatIndex(seg.grid.cellOf({0.0, 0.0})->x(), seg.grid.cellOf({0.0, 0.0})->y())], 1.f);
  EXPECT_EQ((*seg.drivable)[seg.grid.flatIndex(seg.grid.cellOf({30.0, 0.0})->x(), seg.grid.cellOf({30.0, 0.0})->y())], 0.f);
  o.sample_token = "other";
  OCCLOOP_EXPECT_THROW_WITH(source->estimate(o), std::invalid_argument, "has no entry for sample other");
  options.path = (dir / "absent.json").string();
  OCCLOOP_EXPECT_THROW_WITH(makePerceptionSource("pred_segmentation", options), std::invalid_argument, "absent.json");
}

}  // namespace
}  // namespace occloop
