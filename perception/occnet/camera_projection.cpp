#include "perception/occnet/camera_projection.hpp"

#include <stdexcept>

namespace occloop {

torch::Tensor pillarPoints(int64_t h, int64_t w, const std::vector<double>& heights,
                           const std::array<double, 4>& range) {
  if (h < 1 || w < 1 || heights.empty())
    throw std::invalid_argument("pillarPoints: an empty grid or no heights");
  const auto opts = torch::TensorOptions().dtype(torch::kFloat32);
  const double cx = (range[2] - range[0]) / static_cast<double>(w),
               cy = (range[3] - range[1]) / static_cast<double>(h);
  const auto xs = torch::arange(w, opts).add(0.5).mul(cx).add(range[0]);
  const auto ys = torch::arange(h, opts).add(0.5).mul(cy).add(range[1]);
  const auto zs = torch::tensor(std::vector<float>(heights.begin(), heights.end()), opts);
  const auto mesh = torch::meshgrid({ys, xs, zs}, "ij");  // (H, W, D) each
  return torch::stack({mesh[1], mesh[0], mesh[2]}, -1)
      .reshape({h * w, static_cast<int64_t>(heights.size()), 3});
}

namespace {

// Cell centres of a Z x H x W volume in metres, (Z*H*W, 3) x y z, memory order z, y, x.
torch::Tensor gridCentres(int64_t z, int64_t h, int64_t w, const std::array<double, 6>& range) {
  const auto opts = torch::TensorOptions().dtype(torch::kFloat32);
  auto axis = [&](int64_t n, double lo, double hi) {
    return torch::arange(n, opts).add(0.5).mul((hi - lo) / static_cast<double>(n)).add(lo);
  };
  const auto mesh = torch::meshgrid({axis(z, range[2], range[5]), axis(h, range[1], range[4]),
                                     axis(w, range[0], range[3])}, "ij");
  return torch::stack({mesh[2], mesh[1], mesh[0]}, -1).reshape({z * h * w, 3});
}

}  // namespace

torch::Tensor voxelPoints(int64_t z, int64_t h, int64_t w, int64_t anchors, const std::array<double, 6>& range) {
  if (z < 1 || h < 1 || w < 1 || anchors < 1) throw std::invalid_argument("voxelPoints: an empty grid or no anchors");
  const auto opts = torch::TensorOptions().dtype(torch::kFloat32);
  const auto size = torch::tensor({(range[3] - range[0]) / static_cast<double>(w),
                                   (range[4] - range[1]) / static_cast<double>(h),
                                   (range[5] - range[2]) / static_cast<double>(z)}, opts);
  const auto centres = gridCentres(z, h, w, range);  // (Z*H*W, 3)
  const auto t = anchors == 1 ? torch::zeros({1}, opts) : torch::linspace(-0.3, 0.3, anchors, opts);
  return centres.unsqueeze(1) + t.view({1, anchors, 1}) * size.view({1, 1, 3});
}

CameraHits projectToCameras(const torch::Tensor& points, const torch::Tensor& img_from_frame,
                            const std::array<int64_t, 2>& image_hw, double min_depth) {
  if (points.dim() != 4 || points.size(3) != 3 || img_from_frame.dim() != 4 || img_from_frame.size(2) != 4 ||
      img_from_frame.size(3) != 4 || img_from_frame.size(0) != points.size(0)) {
    throw std::invalid_argument(
        "projectToCameras: points (N, Q, D, 3) and projections (N, cams, 4, 4) needed");
  }
  const int64_t n = points.size(0), q = points.size(1), d = points.size(2), cams = img_from_frame.size(1);
  const auto homogeneous =
      torch::cat({points, torch::ones({n, q, d, 1}, points.options())}, -1);  // (N, Q, D, 4)
  // (N, cams, Q * D, 4) = points x P^T per camera.
  const auto flat = homogeneous.view({n, 1, q * d, 4});
  const auto projected = torch::matmul(flat, img_from_frame.to(points.dtype()).transpose(2, 3));
  const auto depth = projected.select(-1, 2);
  const auto safe = depth.clamp_min(min_depth).unsqueeze(-1);
  auto uv = projected.narrow(-1, 0, 2) / safe;  // pixels
  uv = uv /
       torch::tensor({static_cast<float>(image_hw[1]), static_cast<float>(image_hw[0])}, points.options());
  const auto inside = (depth > min_depth) & (uv.select(-1, 0) > 0) & (uv.select(-1, 0) < 1) &
                      (uv.select(-1, 1) > 0) & (uv.select(-1, 1) < 1);
  CameraHits hits;
  hits.uv = uv.view({n, cams, q, d, 2}).permute({1, 0, 2, 3, 4}).contiguous();
  hits.mask = inside.view({n, cams, q, d}).permute({1, 0, 2, 3}).contiguous();
  return hits;
}

}  // namespace occloop
