#include "perception/sources/noisy_source.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/classes/class_tables.hpp"

namespace occloop {
namespace {

Observation observation(const std::string& token) {
  Observation o;
  o.sample_token = token;
  for (int i = 0; i < 40; ++i) {
    Box3D b;
    b.center = {-20.0 + i, 3.0, 0.8};
    b.size = {4.5, 1.9, 1.6};
    b.rotation = quaternionFromYaw(0.0);
    b.category = "vehicle.car";
    o.gt_boxes.push_back(b);
  }
  OccupancyVolume v(VoxelGridSpec::fromRange({-10, -10, -1}, {10, 10, 3}, {0.5, 0.5, 0.5}, "t"), VolumeFrame::Ego,
                    ClassScheme::OpenOcc);
  for (int x = 18; x < 22; ++x) {
    for (int y = 18; y < 22; ++y) v.setLabel(x, y, 3, openocc::kCar);  // a 4 x 4 block
  }
  v.setLabel(5, 5, 0, openocc::kDriveableSurface);  // ground: never grown or shrunk
  o.gt_occupancy = v;
  return o;
}

std::unique_ptr<PerceptionSource> noisy(const std::string& base, NoiseModel m) {
  return makeNoisySource(makePerceptionSource(base), m);
}

TEST(NoisySource, BoxNoiseIsSeededBySampleAndDropsJittersAndAddsBoxes) {
  NoiseModel m;
  m.drop = 0.5;
  m.position_sigma_m = 0.5;
  m.false_positives = 3;
  const auto src = noisy("gt_boxes", m);
  const SceneEstimate a = src->estimate(observation("s1")), b = src->estimate(observation("s1"));
  ASSERT_EQ(a.boxes.size(), b.boxes.size());
  for (std::size_t i = 0; i < a.boxes.size(); ++i) EXPECT_EQ(a.boxes[i].center, b.boxes[i].center);
  const SceneEstimate c = src->estimate(observation("s2"));
  EXPECT_TRUE(c.boxes.size() != a.boxes.size() || c.boxes[0].center != a.boxes[0].center);
  // Over many samples: about half the 40 boxes kept, about 3 false positives added.
  double kept = 0;
  for (int s = 0; s < 200; ++s) kept += src->estimate(observation(fmt::format("t{}", s))).boxes.size();
  EXPECT_NEAR(kept / 200, 20 + 3, 1.5);
  m.drop = 1.0;
  m.false_positives = 0;
  EXPECT_TRUE(noisy("gt_boxes", m)->estimate(observation("s1")).boxes.empty());
  EXPECT_EQ(m.label(), "drop 100%, 0.5 m");
  m.drop = 1.5;
  EXPECT_THROW(noisy("gt_boxes", m), std::invalid_argument);
}

TEST(NoisySource, OccupancyDilationAndErosionChangeObstaclesOnly) {
  NoiseModel m;
  m.dilate = 1;
  const SceneEstimate grown = noisy("gt_occupancy", m)->estimate(observation("s"));
  EXPECT_EQ(grown.occupancy->classCounts()[openocc::kCar], 36);  // 4 x 4 -> 6 x 6
  EXPECT_EQ(grown.occupancy->classCounts()[openocc::kDriveableSurface], 1);
  m.dilate = 0;
  m.erode = 1;
  const SceneEstimate shrunk = noisy("gt_occupancy", m)->estimate(observation("s"));
  EXPECT_EQ(shrunk.occupancy->classCounts()[openocc::kCar], 4);  // 4 x 4 -> 2 x 2
  EXPECT_EQ(shrunk.occupancy->classCounts()[openocc::kDriveableSurface], 1);
  m.dilate = 1;
  EXPECT_THROW(noisy("gt_occupancy", m), std::invalid_argument);
}

}  // namespace
}  // namespace occloop

namespace occloop {
namespace {

// Taking the observation (the closed loop, every step) moves the volume instead of copying it and
// gives the same estimate.
TEST(GtOccupancySource, TakingTheObservationMovesTheVolumeAndGivesTheSameEstimate) {
  const auto source = makePerceptionSource("gt_occupancy");
  Observation o = observation("taken");
  const SceneEstimate copied = source->estimate(o);
  const SceneEstimate taken = source->estimateTaking(o);
  ASSERT_TRUE(copied.occupancy && taken.occupancy);
  EXPECT_EQ(copied.occupancy->labels(), taken.occupancy->labels());
  EXPECT_FALSE(o.gt_occupancy.has_value());
  EXPECT_FALSE(o.gt_boxes.empty());  // the rest stays
  EXPECT_THROW(source->estimateTaking(o), std::invalid_argument);  // nothing left to take
}

}  // namespace
}  // namespace occloop
