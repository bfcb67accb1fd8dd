#include "core/grid/occupancy_volume.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace occloop {

std::string_view toString(VolumeFrame frame) { return frame == VolumeFrame::Lidar ? "lidar" : "ego"; }

VolumeFrame volumeFrameFromString(std::string_view name) {
  if (name == "lidar") return VolumeFrame::Lidar;
  if (name == "ego") return VolumeFrame::Ego;
  throw std::invalid_argument("unknown volume frame '" + std::string(name) + "' (known: lidar, ego)");
}

OccupancyVolume::OccupancyVolume(VoxelGridSpec spec, VolumeFrame frame, ClassScheme scheme)
    : spec_(std::move(spec)), frame_(frame), scheme_(scheme) {
  labels_.assign(static_cast<std::size_t>(spec_.numVoxels()), occloop::freeLabel(scheme_));
}

const std::vector<Eigen::Vector2f>& OccupancyVolume::flow() const {
  if (!flow_) throw std::logic_error("occupancy volume has no flow");
  return *flow_;
}

std::vector<Eigen::Vector2f>& OccupancyVolume::enableFlow() {
  if (!flow_) flow_.emplace(labels_.size(), Eigen::Vector2f::Zero());
  return *flow_;
}

const std::vector<std::uint8_t>& OccupancyVolume::cameraMask() const {
  if (!mask_camera_) throw std::logic_error("occupancy volume has no camera mask");
  return *mask_camera_;
}

const std::vector<std::uint8_t>& OccupancyVolume::lidarMask() const {
  if (!mask_lidar_) throw std::logic_error("occupancy volume has no lidar mask");
  return *mask_lidar_;
}

std::vector<std::uint8_t>& OccupancyVolume::enableCameraMask(std::uint8_t fill) {
  if (!mask_camera_) mask_camera_.emplace(labels_.size(), fill);
  return *mask_camera_;
}

std::vector<std::uint8_t>& OccupancyVolume::enableLidarMask(std::uint8_t fill) {
  if (!mask_lidar_) mask_lidar_.emplace(labels_.size(), fill);
  return *mask_lidar_;
}

std::int64_t OccupancyVolume::numOccupied() const {
  const std::uint8_t free = freeLabel();
  return std::count_if(labels_.begin(), labels_.end(), [free](std::uint8_t l) { return l != free; });
}

std::vector<std::int64_t> OccupancyVolume::classCounts() const {
  std::vector<std::int64_t> counts(numLabels(scheme_), 0);
  for (std::uint8_t l : labels_) {
    if (l >= counts.size()) {
      throw std::out_of_range("label " + std::to_string(l) + " is outside the " + std::string(toString(scheme_)) +
                              " class table");
    }
    ++counts[l];
  }
  return counts;
}

OccupancyVolume OccupancyVolume::withScheme(ClassScheme target, std::int64_t* unmapped) const {
  OccupancyVolume out = *this;
  out.scheme_ = target;
  std::int64_t lost = 0;
  if (target != scheme_) {
    std::array<std::uint8_t, 256> table{};
    const std::uint8_t target_free = occloop::freeLabel(target);
    for (int l = 0; l < numLabels(scheme_); ++l) {
      if (scheme_ == ClassScheme::Occ3D) {
        table[l] = occ3dToOpenOcc(static_cast<std::uint8_t>(l)).value_or(target_free);
      } else {
        table[l] = openOccToOcc3d(static_cast<std::uint8_t>(l));
      }
    }
    const int n_source = numLabels(scheme_);
    for (std::size_t i = 0; i < labels_.size(); ++i) {
      const std::uint8_t l = labels_[i];
      if (l >= n_source) {
        throw std::out_of_range("voxel " + std::to_string(i) + " has label " + std::to_string(l) +
                                ", outside the " + std::string(toString(scheme_)) + " class table");
      }
      if (scheme_ == ClassScheme::Occ3D && l == occ3d::kOthers) ++lost;
      out.labels_[i] = table[l];
    }
  }
  if (unmapped) *unmapped = lost;
  return out;
}

ResampleRule::Kind resampleRuleKindFromString(std::string_view name) {
  if (name == "majority") return ResampleRule::Kind::Majority;
  if (name == "foreground_priority") return ResampleRule::Kind::ForegroundPriority;
  throw std::invalid_argument("unknown resampling rule '" + std::string(name) + "' (known: majority, foreground_priority)");
}

ResampleRule resampleRuleNamed(std::string_view name, double min_foreground_fraction) {
  ResampleRule rule;
  rule.kind = resampleRuleKindFromString(name);
  rule.min_foreground_fraction = min_foreground_fraction;
  return rule;
}

namespace {

// The label a target voxel's sample votes give by `rule` (see ResampleRule).
int votedLabel(const std::vector<int>& votes, int free, int samples, ClassScheme scheme, const ResampleRule& rule) {
  if (rule.kind == ResampleRule::Kind::ForegroundPriority) {
    int best = -1, foreground = 0;
    for (int l = 0; l < int(votes.size()); ++l) {
      if (!isForegroundLabel(scheme, std::uint8_t(l))) continue;
      foreground += votes[std::size_t(l)];
      if (votes[std::size_t(l)] > 0 && (best < 0 || votes[std::size_t(l)] > votes[std::size_t(best)])) best = l;
    }
    if (best >= 0 && foreground >= rule.min_foreground_fraction * samples) return best;
  }
  int best = -1;
  for (int l = 0; l < int(votes.size()); ++l) {
    if (l != free && votes[std::size_t(l)] > 0 && (best < 0 || votes[std::size_t(l)] > votes[std::size_t(best)])) best = l;
  }
  if (best < 0 || votes[std::size_t(best)] < votes[std::size_t(free)]) best = free;
  return best;
}

// Where resampled()'s sample votes reduce to equal votes of whole source voxels: no motion between
// the frames, target voxels that are whole multiples r of the source's on a shared lattice, and k
// samples an axis that split evenly over the r source voxels. Then each source voxel of a target
// voxel's block (those outside the source grid count as free) gets k^3 / (rx ry rz) votes: the same
// votes, in a loop over 20 to 50 times fewer points. Returns the block size r, or nothing.
std::optional<Eigen::Vector3i> alignedBlocks(const VoxelGridSpec& source, const VoxelGridSpec& target,
                                             const SE3& target_from_source, int k) {
  constexpr double kTol = 1e-6;
  if (target_from_source.translation().norm() > kTol ||
      !target_from_source.rotationMatrix().isIdentity(kTol)) {
    return std::nullopt;
  }
  Eigen::Vector3i r;
  for (int a = 0; a < 3; ++a) {
    const double ratio = target.voxel_size[a] / source.voxel_size[a];
    const double offset = (target.min[a] - source.min[a]) / source.voxel_size[a];
    r[a] = static_cast<int>(std::lround(ratio));
    if (r[a] < 1 || std::abs(ratio - r[a]) > kTol || std::abs(offset - std::round(offset)) > kTol || k % r[a] != 0) {
      return std::nullopt;
    }
  }
  return r;
}

}  // namespace

void OccupancyVolume::resampleBlocks(OccupancyVolume& out, const Eigen::Vector3i& r, int k, const ResampleRule& rule) const {
  const VoxelGridSpec& t = out.spec_;
  const int weight = (k / r.x()) * (k / r.y()) * (k / r.z()), samples = k * k * k;
  const std::uint8_t free = freeLabel();
  Eigen::Vector3i offset;
  for (int a = 0; a < 3; ++a) offset[a] = static_cast<int>(std::lround((t.min[a] - spec_.min[a]) / spec_.voxel_size[a]));
  std::vector<int> votes(numLabels(scheme_));
  std::vector<std::int64_t> block;  // source voxels of the target voxel inside the source grid
  for (int z = 0; z < t.dims.z(); ++z) {
    for (int y = 0; y < t.dims.y(); ++y) {
      for (int x = 0; x < t.dims.x(); ++x) {
        std::fill(votes.begin(), votes.end(), 0);
        block.clear();
        const Eigen::Vector3i first = offset + Eigen::Vector3i(x, y, z).cwiseProduct(r);
        for (int dz = 0; dz < r.z(); ++dz) {
          for (int dy = 0; dy < r.y(); ++dy) {
            for (int dx = 0; dx < r.x(); ++dx) {
              const Eigen::Vector3i i = first + Eigen::Vector3i(dx, dy, dz);
              if (!spec_.contains(i)) {
                votes[free] += weight;
                continue;
              }
              block.push_back(spec_.flatIndex(i));
              votes[labels_[std::size_t(block.back())]] += weight;
            }
          }
        }
        const int best = votedLabel(votes, free, samples, scheme_, rule);
        const std::int64_t flat = t.flatIndex(x, y, z);
        out.labels_[std::size_t(flat)] = static_cast<std::uint8_t>(best);
        if (!flow_ || best == free) continue;
        Eigen::Vector2f sum = Eigen::Vector2f::Zero();
        int n = 0;
        for (const std::int64_t b : block) {
          if (labels_[std::size_t(b)] == best) sum += (*flow_)[std::size_t(b)], ++n;
        }
        if (n > 0) (*out.flow_)[std::size_t(flat)] = sum / static_cast<float>(n);
      }
    }
  }
}

OccupancyVolume OccupancyVolume::resampled(const VoxelGridSpec& target_spec, VolumeFrame target_frame,
                                           const SE3& target_from_source, const ResampleRule& rule) const {
  OccupancyVolume out(target_spec, target_frame, scheme_);
  const SE3 source_from_target = target_from_source.inverse();
  const double ratio = (target_spec.voxel_size.cwiseQuotient(spec_.voxel_size)).maxCoeff();
  const int k = std::max(2, static_cast<int>(std::ceil(ratio)) * 2);
  const std::uint8_t free = freeLabel();
  const int n_labels = numLabels(scheme_);
  if (flow_) out.enableFlow();
  const Eigen::Matrix2f rot2 = target_from_source.rotationMatrix().topLeftCorner<2, 2>().cast<float>();

  if (const auto blocks = alignedBlocks(spec_, target_spec, target_from_source, k)) {
    resampleBlocks(out, *blocks, k, rule);
    return out;
  }
  std::vector<int> votes(n_labels);
  std::vector<std::int64_t> sample_flat(static_cast<std::size_t>(k) * k * k);
  std::vector<std::uint8_t> sample_label(sample_flat.size());
  for (int z = 0; z < target_spec.dims.z(); ++z) {
    for (int y = 0; y < target_spec.dims.y(); ++y) {
      for (int x = 0; x < target_spec.dims.x(); ++x) {
        std::fill(votes.begin(), votes.end(), 0);
        int s = 0;
        for (int dz = 0; dz < k; ++dz) {
          for (int dy = 0; dy < k; ++dy) {
            for (int dx = 0; dx < k; ++dx, ++s) {
              const Eigen::Vector3d frac((x + (dx + 0.5) / k), (y + (dy + 0.5) / k), (z + (dz + 0.5) / k));
              const Eigen::Vector3d p_target = target_spec.min + target_spec.voxel_size.cwiseProduct(frac);
              const auto idx = spec_.indexOf(source_from_target * p_target);
              sample_flat[s] = idx ? spec_.flatIndex(*idx) : -1;
              sample_label[s] = idx ? labels_[sample_flat[s]] : free;
              ++votes[sample_label[s]];
            }
          }
        }
        const int best = votedLabel(votes, free, s, scheme_, rule);
        const std::int64_t flat = target_spec.flatIndex(x, y, z);
        out.labels_[flat] = static_cast<std::uint8_t>(best);
        if (flow_ && best != free) {
          Eigen::Vector2f sum = Eigen::Vector2f::Zero();
          int n = 0;
          for (std::size_t i = 0; i < sample_flat.size(); ++i) {
            if (sample_label[i] == best && sample_flat[i] >= 0) {
              sum += (*flow_)[sample_flat[i]];
              ++n;
            }
          }
          if (n > 0) (*out.flow_)[flat] = rot2 * (sum / static_cast<float>(n));
        }
      }
    }
  }
  return out;
}

}  // namespace occloop
