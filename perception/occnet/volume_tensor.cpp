#include "perception/occnet/volume_tensor.hpp"

#include <stdexcept>

namespace occloop {

torch::Tensor labelsToTensor(const OccupancyVolume& volume) {
  const auto& d = volume.spec().dims;
  auto t = torch::from_blob(const_cast<std::uint8_t*>(volume.labels().data()), {d.z(), d.y(), d.x()},
                            torch::TensorOptions().dtype(torch::kUInt8));
  return t.to(torch::kInt64);  // copies, so the tensor does not alias the volume
}

OccupancyVolume volumeFromScores(const torch::Tensor& scores, const VoxelGridSpec& spec, VolumeFrame frame,
                                 ClassScheme scheme, float free_score) {
  const int classes = numLabels(scheme) - 1;
  if (scores.dim() != 4 || scores.size(0) != classes || scores.size(1) != spec.dims.z() ||
      scores.size(2) != spec.dims.y() || scores.size(3) != spec.dims.x()) {
    throw std::invalid_argument("volumeFromScores: expected scores of shape (" + std::to_string(classes) + ", " +
                                std::to_string(spec.dims.z()) + ", " + std::to_string(spec.dims.y()) + ", " +
                                std::to_string(spec.dims.x()) + ")");
  }
  auto s = scores.to(torch::kCPU, torch::kFloat32);
  auto with_free = torch::cat({s, torch::full({1, s.size(1), s.size(2), s.size(3)}, free_score)}, 0);
  auto labels = with_free.argmax(0).to(torch::kUInt8).contiguous();
  OccupancyVolume out(spec, frame, scheme);
  std::memcpy(out.labels().data(), labels.data_ptr<std::uint8_t>(), out.labels().size());
  return out;
}

}  // namespace occloop
