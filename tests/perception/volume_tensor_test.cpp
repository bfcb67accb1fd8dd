#include "perception/occnet/volume_tensor.hpp"

#include <gtest/gtest.h>

namespace occloop {
namespace {

TEST(VolumeTensor, LabelsKeepTheZYXLayout) {
  const auto spec = VoxelGridSpec::fromRange({0, 0, 0}, {3, 2, 2}, {1, 1, 1});
  OccupancyVolume v(spec, VolumeFrame::Ego, ClassScheme::OpenOcc);
  v.setLabel(2, 1, 0, openocc::kBus);
  const torch::Tensor t = labelsToTensor(v);
  EXPECT_EQ(t.sizes(), (std::vector<std::int64_t>{2, 2, 3}));
  EXPECT_EQ(t[0][1][2].item<std::int64_t>(), openocc::kBus);
  EXPECT_EQ(t[1][1][2].item<std::int64_t>(), openocc::kFree);
}

TEST(VolumeTensor, FreeWinsWhereNoScoreBeatsTheConstant) {
  const auto spec = VoxelGridSpec::fromRange({0, 0, 0}, {2, 1, 1}, {1, 1, 1});
  torch::Tensor scores = torch::zeros({16, 1, 1, 2});
  scores[openocc::kPedestrian][0][0][1] = 0.9;  // voxel x = 1
  scores[openocc::kCar][0][0][0] = 0.2;         // below 0.25: free
  const OccupancyVolume v = volumeFromScores(scores, spec, VolumeFrame::Ego, ClassScheme::OpenOcc);
  EXPECT_EQ(v.label(0, 0, 0), openocc::kFree);
  EXPECT_EQ(v.label(1, 0, 0), openocc::kPedestrian);
  EXPECT_THROW(volumeFromScores(torch::zeros({3, 1, 1, 2}), spec, VolumeFrame::Ego, ClassScheme::OpenOcc),
               std::invalid_argument);
}

}  // namespace
}  // namespace occloop
