#pragma once
// Conversions between OccupancyVolume and torch tensors, in the (Z, Y, X) layout of the volume's
// flat order (OccNet's voxel descriptor V_t is Z x H x W x C).

#include <torch/torch.h>

#include "core/grid/occupancy_volume.hpp"

namespace occloop {

// Labels as an int64 tensor of shape (Z, Y, X).
torch::Tensor labelsToTensor(const OccupancyVolume& volume);

// Per-voxel class scores (C, Z, Y, X) for the C semantic classes of `scheme` (free excluded) ->
// a volume. As in OccNet, free has no channel: a constant score `free_score` is appended before
// the argmax (0.25 for sigmoid scores).
OccupancyVolume volumeFromScores(const torch::Tensor& scores, const VoxelGridSpec& spec, VolumeFrame frame,
                                 ClassScheme scheme, float free_score = 0.25f);

}  // namespace occloop
