#include "perception/metrics/occupancy_baselines.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/classes/class_tables.hpp"

namespace occloop {

namespace {

bool isGround(int label) {
  return label == openocc::kDriveableSurface || label == openocc::kOtherFlat || label == openocc::kSidewalk ||
         label == openocc::kTerrain;
}

}  // namespace

OccupancyBaselineFit::OccupancyBaselineFit(const VoxelGridSpec& spec, VolumeFrame frame)
    : spec_(spec), frame_(frame), labels_(freeLabel(ClassScheme::OpenOcc) + 1),
      counts_(static_cast<std::size_t>(spec.numVoxels()) * static_cast<std::size_t>(labels_), 0) {}

void OccupancyBaselineFit::add(const OccupancyVolume& v) {
  if (v.scheme() != ClassScheme::OpenOcc) throw std::invalid_argument("occupancy baseline: training volumes must be OpenOcc labels");
  if (!v.spec().sameGrid(spec_)) {
    throw std::invalid_argument("occupancy baseline: a training volume is on " + v.spec().describe() + ", the fit on " +
                                spec_.describe());
  }
  const auto& labels = v.labels();
  for (std::size_t i = 0; i < labels.size(); ++i) ++counts_[i * static_cast<std::size_t>(labels_) + labels[i]];
  ++volumes_;
}

OccupancyVolume OccupancyBaselineFit::predict(const std::string& kind) const {
  if (volumes_ == 0) throw std::logic_error("occupancy baseline: no training volume was added");
  if (kind == "ground") return ground();
  if (kind == "majority") return majority();
  throw std::invalid_argument("occupancy baseline: unknown kind '" + kind + "' (ground, majority)");
}

OccupancyVolume OccupancyBaselineFit::ground() const {
  const Eigen::Vector3i d = spec_.dims;
  std::vector<std::uint64_t> per_layer(static_cast<std::size_t>(d.z()), 0);
  std::vector<std::uint64_t> per_class(static_cast<std::size_t>(labels_), 0);
  for (int z = 0; z < d.z(); ++z) {
    for (int y = 0; y < d.y(); ++y) {
      for (int x = 0; x < d.x(); ++x) {
        const std::size_t base = static_cast<std::size_t>(spec_.flatIndex(x, y, z)) * static_cast<std::size_t>(labels_);
        for (int l = 0; l < labels_; ++l) {
          if (isGround(l)) per_layer[static_cast<std::size_t>(z)] += counts_[base + static_cast<std::size_t>(l)];
        }
      }
    }
  }
  const int layer = static_cast<int>(std::max_element(per_layer.begin(), per_layer.end()) - per_layer.begin());
  OccupancyVolume v(spec_, frame_, ClassScheme::OpenOcc);
  if (per_layer[static_cast<std::size_t>(layer)] == 0) return v;  // no ground in the training volumes: all free
  for (int y = 0; y < d.y(); ++y) {
    for (int x = 0; x < d.x(); ++x) {
      const std::size_t base = static_cast<std::size_t>(spec_.flatIndex(x, y, layer)) * static_cast<std::size_t>(labels_);
      for (int l = 0; l < labels_; ++l) {
        if (isGround(l)) per_class[static_cast<std::size_t>(l)] += counts_[base + static_cast<std::size_t>(l)];
      }
    }
  }
  const auto cls = static_cast<std::uint8_t>(std::max_element(per_class.begin(), per_class.end()) - per_class.begin());
  for (int y = 0; y < d.y(); ++y) {
    for (int x = 0; x < d.x(); ++x) v.setLabel(x, y, layer, cls);
  }
  return v;
}

OccupancyVolume OccupancyBaselineFit::majority() const {
  OccupancyVolume v(spec_, frame_, ClassScheme::OpenOcc);
  auto& labels = v.labels();
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const auto* c = &counts_[i * static_cast<std::size_t>(labels_)];
    labels[i] = static_cast<std::uint8_t>(std::max_element(c, c + labels_) - c);  // the first maximum: the lower label
  }
  return v;
}

OccupancyVolume coarseOracle(const OccupancyVolume& gt, const Eigen::Vector3i& coarse_dims, const ResampleRule& rule) {
  const VoxelGridSpec& fine = gt.spec();
  const Eigen::Vector3d size = (fine.max() - fine.min).cwiseQuotient(coarse_dims.cast<double>());
  const VoxelGridSpec coarse = VoxelGridSpec::fromRange(fine.min, fine.max(), size);
  return gt.resampled(coarse, gt.frame(), SE3(), rule).resampled(fine, gt.frame(), SE3());
}

}  // namespace occloop
