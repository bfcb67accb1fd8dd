#pragma once
// Where OccNet's queries look in the images (BEVFormer's spatial cross-attention, OccNet's voxel
// spatial cross-attention): 3-D reference points of the queries projected into every camera.

#include <torch/torch.h>

#include <array>
#include <vector>

namespace occloop {

// The reference points of BEV queries: for each cell of an H x W BEV (row y, column x, cell
// centres) a pillar of points at `heights` (metres), in the BEV's frame: (H * W, D, 3), x y z.
// `range` is {x_min, y_min, x_max, y_max} (metres).
torch::Tensor pillarPoints(int64_t h, int64_t w, const std::vector<double>& heights,
                           const std::array<double, 4>& range);

// The reference points of voxel queries: for each cell of a Z x H x W volume (memory order z, y,
// x) `anchors` points on the cell's diagonal, at the centre plus t_j times the voxel size on all
// three axes, t = linspace(-0.3, 0.3, anchors) (OccNet's {-0.3, -0.1, 0.1, 0.3} for four; the
// centre for one): (Z * H * W, anchors, 3). `range` is {x_min, y_min, z_min, x_max, y_max, z_max}.
torch::Tensor voxelPoints(int64_t z, int64_t h, int64_t w, int64_t anchors, const std::array<double, 6>& range);

struct CameraHits {
  torch::Tensor uv;    // (cams, N, Q, D, 2): image coordinates normalized to [0, 1] (u / W, v / H)
  torch::Tensor mask;  // (cams, N, Q, D): in front of the camera and inside the image
};

// points (N, Q, D, 3) in the frame `img_from_frame` (N, cams, 4, 4: intrinsics x camera from
// frame, the projection matrix "lidar2img" of the reference) maps to pixels of an image of
// `image_hw` = {H, W}; a point counts as seen when its depth exceeds `min_depth`.
CameraHits projectToCameras(const torch::Tensor& points, const torch::Tensor& img_from_frame,
                            const std::array<int64_t, 2>& image_hw, double min_depth = 1e-5);

}  // namespace occloop
