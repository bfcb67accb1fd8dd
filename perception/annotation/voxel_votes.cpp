#include "perception/annotation/voxel_votes.hpp"

#include <algorithm>

#include "core/classes/class_tables.hpp"
#include "perception/annotation/scene_sweeps.hpp"

namespace occloop {
namespace {

bool isGround(std::uint8_t label) {
  return label == openocc::kDriveableSurface || label == openocc::kSidewalk || label == openocc::kTerrain;
}

// The most common of `counts` (ties: the lower index); -1 when all are 0.
template <std::size_t N>
int argmaxCount(const std::array<std::uint32_t, N>& counts, int n) {
  int best = -1;
  std::uint32_t best_count = 0;
  for (int k = 0; k < n; ++k) {
    if (counts[std::size_t(k)] > best_count) {
      best = k;
      best_count = counts[std::size_t(k)];
    }
  }
  return best;
}

}  // namespace

VoxelVotes::VoxelVotes(const VoxelGridSpec& spec) : spec_(spec), slot_(std::size_t(spec.numVoxels()), -1) {}

VoxelVotes::Votes& VoxelVotes::at(std::int64_t flat) {
  std::int32_t& s = slot_[std::size_t(flat)];
  if (s < 0) {
    s = std::int32_t(votes_.size());
    votes_.emplace_back();
    flat_.push_back(flat);
  }
  return votes_[std::size_t(s)];
}

void VoxelVotes::add(std::int64_t flat, std::uint8_t label) {
  Votes& v = at(flat);
  ++v.count[label == kUnlabelled ? kClasses : std::size_t(label)];
}

void VoxelVotes::addObjectPoint(std::int64_t flat, std::uint8_t label, std::int32_t object) {
  Votes& v = at(flat);
  ++v.count[std::size_t(label)];
  if (v.current_object != object) {
    v.current_object = object;
    v.current_points = 0;
  }
  if (++v.current_points > v.object_points) {
    v.object_points = v.current_points;
    v.object = object;
  }
}

std::vector<std::uint8_t> VoxelVotes::majority() const {
  std::vector<std::uint8_t> labels(std::size_t(spec_.numVoxels()), openocc::kFree);
  for (std::size_t s = 0; s < votes_.size(); ++s) {
    const int best = argmaxCount(votes_[s].count, kClasses);
    labels[std::size_t(flat_[s])] = best >= 0 ? std::uint8_t(best) : kUnlabelled;
  }
  return labels;
}

std::int32_t VoxelVotes::dominantObject(std::int64_t flat) const {
  const std::int32_t s = slot_[std::size_t(flat)];
  return s < 0 ? -1 : votes_[std::size_t(s)].object;
}

void propagateLabels(const VoxelGridSpec& spec, std::vector<std::uint8_t>& labels, int radius, bool background_only) {
  const std::vector<std::uint8_t> voted = labels;
  const Eigen::Vector3i dims = spec.dims;
  const std::uint8_t first = background_only ? openocc::kFirstBackground : 0;
  auto labelled = [first](std::uint8_t l) { return l >= first && l < openocc::kFree; };
  for (std::int64_t flat = 0; flat < spec.numVoxels(); ++flat) {
    if (voted[std::size_t(flat)] != kUnlabelled) continue;
    const Eigen::Vector3i c = spec.unflatten(flat);
    std::uint8_t result = openocc::kFree;
    for (int r = 1; r <= radius && result == openocc::kFree; ++r) {
      std::array<std::uint32_t, 16> counts{};
      const Eigen::Vector3i lo = (c.array() - r).max(0), hi = (c + Eigen::Vector3i::Constant(r)).cwiseMin(dims - Eigen::Vector3i::Ones());
      for (int z = lo.z(); z <= hi.z(); ++z) {
        for (int y = lo.y(); y <= hi.y(); ++y) {
          for (int x = lo.x(); x <= hi.x(); ++x) {
            const int d = std::max({std::abs(x - c.x()), std::abs(y - c.y()), std::abs(z - c.z())});
            if (d != r) continue;  // the shell at distance r only
            const std::uint8_t l = voted[std::size_t(spec.flatIndex(x, y, z))];
            if (labelled(l)) ++counts[l];
          }
        }
      }
      const int best = argmaxCount(counts, 16);
      if (best >= 0) result = std::uint8_t(best);
    }
    labels[std::size_t(flat)] = result;
  }
}

void fillGroundHoles(const VoxelGridSpec& spec, std::vector<std::uint8_t>& labels, int min_neighbours, int passes) {
  const int nx = spec.dims.x(), ny = spec.dims.y();
  for (int pass = 0; pass < passes; ++pass) {
    const std::vector<std::uint8_t> before = labels;
    std::int64_t filled = 0;
    for (int z = 0; z < spec.dims.z(); ++z) {
      for (int y = 0; y < ny; ++y) {
        for (int x = 0; x < nx; ++x) {
          const std::int64_t flat = spec.flatIndex(x, y, z);
          if (before[std::size_t(flat)] != openocc::kFree) continue;
          std::array<std::uint32_t, 16> counts{};
          int ground = 0;
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              if ((dx == 0 && dy == 0) || x + dx < 0 || y + dy < 0 || x + dx >= nx || y + dy >= ny) continue;
              const std::uint8_t l = before[std::size_t(spec.flatIndex(x + dx, y + dy, z))];
              if (isGround(l)) {
                ++counts[l];
                ++ground;
              }
            }
          }
          if (ground < min_neighbours) continue;
          labels[std::size_t(flat)] = std::uint8_t(argmaxCount(counts, 16));
          ++filled;
        }
      }
    }
    if (filled == 0) break;
  }
}

}  // namespace occloop
