// Reference points of BEV pillars and their projection into cameras.

#include "perception/occnet/camera_projection.hpp"

#include <gtest/gtest.h>

namespace occloop {
namespace {

TEST(CameraProjection, PillarsSitAtCellCentresAndTheGivenHeights) {
  const auto p = pillarPoints(2, 4, {-1.0, 2.0}, {-4.0, -2.0, 4.0, 2.0});  // 2 m cells
  ASSERT_EQ(p.sizes(), (std::vector<int64_t>{8, 2, 3}));
  // Row 1, column 2: x = -4 + 2.5 * 2 = 1, y = -2 + 1.5 * 2 = 1.
  EXPECT_FLOAT_EQ(p[1 * 4 + 2][0][0].item<float>(), 1.0f);
  EXPECT_FLOAT_EQ(p[1 * 4 + 2][0][1].item<float>(), 1.0f);
  EXPECT_FLOAT_EQ(p[1 * 4 + 2][1][2].item<float>(), 2.0f);
}

// OccNet's four points of a voxel on its diagonal: the centre plus {-0.3, -0.1, 0.1, 0.3} of
// the voxel's size on every axis.
TEST(CameraProjection, VoxelPointsSitOnEachVoxelsDiagonal) {
  const auto p = voxelPoints(2, 1, 2, 4, {0.0, 0.0, -1.0, 4.0, 1.0, 3.0});  // 2 x 1 x 2 m voxels
  ASSERT_EQ(p.sizes(), (std::vector<int64_t>{4, 4, 3}));
  // Voxel (z 1, y 0, x 1): centre (3, 0.5, 2); anchor 0 at -0.3 voxel sizes.
  const auto v = p[1 * 2 + 1];
  EXPECT_NEAR(v[0][0].item<float>(), 3.0 - 0.6, 1e-6);
  EXPECT_NEAR(v[0][1].item<float>(), 0.5 - 0.3, 1e-6);
  EXPECT_NEAR(v[0][2].item<float>(), 2.0 - 0.6, 1e-6);
  EXPECT_NEAR(v[2][2].item<float>(), 2.0 + 0.2, 1e-6);
  EXPECT_NEAR(voxelPoints(1, 1, 1, 1, {0.0, 0.0, 0.0, 1.0, 1.0, 1.0})[0][0][2].item<float>(), 0.5, 1e-6);
}

// A camera at the origin looking along +x (image right = -y, down = -z), f = 100 px, principal
// point (50, 40) in a 100 x 80 image.
torch::Tensor forwardCamera() {
  auto cam_from_frame = torch::zeros({4, 4});
  cam_from_frame[0][1] = -1;  // x_cam = -y
  cam_from_frame[1][2] = -1;  // y_cam = -z
  cam_from_frame[2][0] = 1;   // z_cam = x (depth)
  cam_from_frame[3][3] = 1;
  auto k = torch::eye(4);
  k[0][0] = 100;
  k[1][1] = 100;
  k[0][2] = 50;
  k[1][2] = 40;
  return torch::matmul(k, cam_from_frame);
}

TEST(CameraProjection, PointsAheadLandInTheImageAndOthersAreMasked) {
  const auto p =
      torch::tensor({10.0f, 0.0f, 0.0f, -10.0f, 0.0f, 0.0f, 10.0f, 10.0f, 0.0f, 10.0f, -2.0f, 1.0f})
          .view({1, 4, 1, 3});  // ahead; behind; far left; ahead, right and up
  const auto proj = torch::stack({forwardCamera(), torch::eye(4)}).unsqueeze(0);  // 2 cameras
  const CameraHits h = projectToCameras(p, proj, {80, 100});
  ASSERT_EQ(h.uv.sizes(), (std::vector<int64_t>{2, 1, 4, 1, 2}));
  EXPECT_FLOAT_EQ(h.uv[0][0][0][0][0].item<float>(), 0.5f);
  EXPECT_FLOAT_EQ(h.uv[0][0][0][0][1].item<float>(), 0.5f);
  EXPECT_TRUE(h.mask[0][0][0][0].item<bool>());
  EXPECT_FALSE(h.mask[0][0][1][0].item<bool>());  // behind the camera
  EXPECT_FALSE(h.mask[0][0][2][0].item<bool>());  // u = 50 + 100 * (-10 / 10) = -50: outside
  // (10, -2, 1): u = 50 + 100 * 2 / 10 = 70, v = 40 - 100 * 1 / 10 = 30.
  EXPECT_FLOAT_EQ(h.uv[0][0][3][0][0].item<float>(), 0.7f);
  EXPECT_FLOAT_EQ(h.uv[0][0][3][0][1].item<float>(), 30.0f / 80.0f);
  EXPECT_TRUE(h.mask[0][0][3][0].item<bool>());
}

}  // namespace
}  // namespace occloop
