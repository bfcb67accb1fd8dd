#pragma once
// Voxel labels from labelled points: per-voxel votes, the majority vote, label propagation into
// voxels whose points carry no label, and hole filling in the ground layers. Labels are OpenOcc's
// (0-15, free 16); kUnlabelled (perception/annotation/scene_sweeps.hpp) marks a voxel still to be
// labelled.

#include <array>
#include <cstdint>
#include <vector>

#include "core/grid/voxel_grid.hpp"

namespace occloop {

class VoxelVotes {
 public:
  explicit VoxelVotes(const VoxelGridSpec& spec);
  const VoxelGridSpec& spec() const { return spec_; }

  // One point in voxel `flat`: an OpenOcc class (0-15) or kUnlabelled.
  void add(std::int64_t flat, std::uint8_t label);
  // One point of annotated object `object` (>= 0). An object's points must come one object after
  // another: the voxel remembers the object with the most points (its flow).
  void addObjectPoint(std::int64_t flat, std::uint8_t label, std::int32_t object);

  // Per voxel: the label with the most points (ties: the lower class); kUnlabelled where every
  // point is unlabelled; free where no point fell.
  std::vector<std::uint8_t> majority() const;
  // The object with the most points in the voxel, -1 where none.
  std::int32_t dominantObject(std::int64_t flat) const;
  std::int64_t touchedVoxels() const { return std::int64_t(votes_.size()); }

 private:
  static constexpr int kClasses = 16;
  struct Votes {
    std::array<std::uint32_t, kClasses + 1> count{};  // classes, then unlabelled
    std::int32_t object = -1, current_object = -1;
    std::uint32_t object_points = 0, current_points = 0;
  };
  Votes& at(std::int64_t flat);

  VoxelGridSpec spec_;
  std::vector<std::int32_t> slot_;  // per voxel: index into votes_, -1 = no point
  std::vector<std::int64_t> flat_;  // per slot: its voxel
  std::vector<Votes> votes_;
};

// Gives each kUnlabelled voxel the most common label among the labelled occupied voxels of the
// nearest Chebyshev shell (distance 1 .. radius) that has any (ties: the lower class); voxels with
// none within `radius` become free (unknown is dropped). Only labels from the majority vote count:
// propagated labels do not spread further. With `background_only` only background classes spread
// (after the split, objects are labelled by their boxes and the unlabelled points are background).
void propagateLabels(const VoxelGridSpec& spec, std::vector<std::uint8_t>& labels, int radius,
                     bool background_only = false);

// In `passes` rounds, each free voxel with at least `min_neighbours` of its 8 neighbours in the
// same layer labelled ground (driveable surface, sidewalk, terrain) takes the most common of those
// (ties: the lower class). A round reads the labels as they were before it. A one-voxel hole in a
// road is filled; the free voxel beside a kerb (ground on one side, 3 of 8) is not.
void fillGroundHoles(const VoxelGridSpec& spec, std::vector<std::uint8_t>& labels, int min_neighbours, int passes);

}  // namespace occloop
