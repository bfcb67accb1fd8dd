#pragma once
// A semantic occupancy volume: one label per voxel of a VoxelGridSpec, with optional per-voxel
// flow (vx, vy in m/s, in the volume's frame) and visibility masks, in the class scheme and frame
// its source uses. Storage is in the grid's flat order (z-major, then y, then x).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "core/classes/class_tables.hpp"
#include "core/geometry/transform.hpp"
#include "core/grid/voxel_grid.hpp"

namespace occloop {

// The frame a volume is expressed in: OpenOcc v1 uses the LiDAR frame of the key frame, Occ3D
// and OpenOcc v2 the ego frame.
enum class VolumeFrame { Lidar, Ego };

// How resampled() picks a target voxel's label from its samples.
//  - Majority: the most frequent label, free included (occupied labels win ties against free).
//  - ForegroundPriority: where at least `min_foreground_fraction` of the samples are foreground
//    (an object class), the most frequent foreground label (ties: the lower); elsewhere Majority.
//    Small objects (a pedestrian in a 2 x 2 x 1 m voxel) survive a coarse grid.
struct ResampleRule {
  enum class Kind { Majority, ForegroundPriority };
  Kind kind = Kind::Majority;
  double min_foreground_fraction = 0.125;
};
// "majority" | "foreground_priority"; std::invalid_argument naming the known ones otherwise.
ResampleRule::Kind resampleRuleKindFromString(std::string_view name);
// The rule named `name` with its foreground share (the configs' and the command line's form).
ResampleRule resampleRuleNamed(std::string_view name, double min_foreground_fraction);
std::string_view toString(VolumeFrame frame);
VolumeFrame volumeFrameFromString(std::string_view name);  // "lidar" | "ego"

class OccupancyVolume {
 public:
  OccupancyVolume() = default;
  // All voxels free.
  OccupancyVolume(VoxelGridSpec spec, VolumeFrame frame, ClassScheme scheme);

  const VoxelGridSpec& spec() const { return spec_; }
  VolumeFrame frame() const { return frame_; }
  ClassScheme scheme() const { return scheme_; }
  std::uint8_t freeLabel() const { return occloop::freeLabel(scheme_); }

  std::uint8_t label(int x, int y, int z) const { return labels_[spec_.flatIndex(x, y, z)]; }
  void setLabel(int x, int y, int z, std::uint8_t label) { labels_[spec_.flatIndex(x, y, z)] = label; }
  const std::vector<std::uint8_t>& labels() const { return labels_; }
  std::vector<std::uint8_t>& labels() { return labels_; }
  bool isOccupied(std::int64_t flat) const { return labels_[flat] != freeLabel(); }

  bool hasFlow() const { return flow_.has_value(); }
  const std::vector<Eigen::Vector2f>& flow() const;
  std::vector<Eigen::Vector2f>& enableFlow();  // zero-initialised on first call

  bool hasCameraMask() const { return mask_camera_.has_value(); }
  bool hasLidarMask() const { return mask_lidar_.has_value(); }
  const std::vector<std::uint8_t>& cameraMask() const;
  const std::vector<std::uint8_t>& lidarMask() const;
  std::vector<std::uint8_t>& enableCameraMask(std::uint8_t fill = 0);
  std::vector<std::uint8_t>& enableLidarMask(std::uint8_t fill = 0);
  void dropCameraMask() { mask_camera_.reset(); }
  void dropLidarMask() { mask_lidar_.reset(); }

  std::int64_t numOccupied() const;
  // Voxel count per label, numLabels(scheme()) entries.
  std::vector<std::int64_t> classCounts() const;

  // The same content in another class scheme. Labels without a counterpart (Occ3D "others")
  // become free; `unmapped` (if given) receives how many voxels that affected.
  OccupancyVolume withScheme(ClassScheme target, std::int64_t* unmapped = nullptr) const;

  // Resamples onto another grid by a vote per target voxel: each target voxel samples k x k x k
  // points (k from the ratio of voxel sizes, at least 2), looks each up in this volume (outside =
  // free) and takes a label by `rule` (default: the most frequent; occupied labels win ties
  // against free).
  // `target_from_source` maps source-frame coordinates into the target frame. Flow is averaged
  // over the samples of the winning label and rotated into the target frame; masks are dropped.
  OccupancyVolume resampled(const VoxelGridSpec& target_spec, VolumeFrame target_frame,
                            const SE3& target_from_source, const ResampleRule& rule = {}) const;

 private:
  // resampled() where each target voxel is a whole block of r source voxels (no motion between
  // the frames): the same votes counted per source voxel.
  void resampleBlocks(OccupancyVolume& out, const Eigen::Vector3i& r, int k, const ResampleRule& rule) const;

  VoxelGridSpec spec_;
  VolumeFrame frame_ = VolumeFrame::Ego;
  ClassScheme scheme_ = ClassScheme::OpenOcc;
  std::vector<std::uint8_t> labels_;
  std::optional<std::vector<Eigen::Vector2f>> flow_;
  std::optional<std::vector<std::uint8_t>> mask_camera_;
  std::optional<std::vector<std::uint8_t>> mask_lidar_;
};

}  // namespace occloop
