#pragma once
// Occupancy ground-truth formats of the field (reference.md section 1):
//  - OpenOcc v1: sparse `NNN_occ.npy` (N,2) [flat index, class], `NNN_flow.npy` (N,2) vx,vy
//    row-aligned with it, `NNN_occ_invalid.npy` flat indices not visible from the cameras, and an
//    index JSON (scene -> sample token -> paths). The grid and frame travel in the index JSON.
//  - Occ3D-nuScenes `labels.npz`: semantics, mask_lidar, mask_camera, (200,200,16) uint8 [x][y][z].
//  - OpenOcc v2 `labels.npz`: semantics (200,200,16) uint8 and flow (200,200,16,2) float, [x][y][z].

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/formats/npy.hpp"
#include "core/grid/occupancy_volume.hpp"

namespace occloop {

enum class OccFormat { OpenOccV1, Occ3D, OpenOccV2 };
std::string_view toString(OccFormat format);  // "openocc_v1" | "occ3d" | "openocc_v2"
OccFormat occFormatFromString(std::string_view name);

// ---- Occ3D ----
OccupancyVolume readOcc3d(const std::filesystem::path& npz);
// Writes an Occ3D-scheme volume on a grid of the stored shape; masks absent from the volume are
// written as all ones (mask_camera / mask_lidar) so that every voxel counts.
void writeOcc3d(const std::filesystem::path& npz, const OccupancyVolume& volume);

// ---- OpenOcc v2 ----
OccupancyVolume readOpenOccV2(const std::filesystem::path& npz);
void writeOpenOccV2(const std::filesystem::path& npz, const OccupancyVolume& volume);

// ---- OpenOcc v1 ----
struct OpenOccV1Files {
  std::filesystem::path occ, flow, invalid;
  // From "<dir>/NNN_occ.npy" or the prefix "<dir>/NNN".
  static OpenOccV1Files fromPath(const std::filesystem::path& occ_file_or_prefix);
};
// Reads the sparse files (flow and invalid when present) onto `spec` (default: the openocc_v1 grid).
OccupancyVolume readOpenOccV1(const std::filesystem::path& occ_file, const VoxelGridSpec& spec,
                              VolumeFrame frame = VolumeFrame::Lidar);
// Writes the occupied voxels (and flow and invalid files when the volume has them).
OpenOccV1Files writeOpenOccV1(const std::filesystem::path& prefix, const OccupancyVolume& volume);

struct OpenOccIndexEntry {
  std::string scene;
  std::string sample_token;
  std::filesystem::path occ, flow, invalid;  // relative to the index file's folder, or absolute
};
struct OpenOccIndex {
  VoxelGridSpec spec = VoxelGridSpec::preset("openocc_v1");
  VolumeFrame frame = VolumeFrame::Lidar;
  std::vector<OpenOccIndexEntry> entries;
};
// Reads the project's index (with "grid" metadata) or the published layout (scene -> token ->
// paths, openocc_v1 grid assumed).
OpenOccIndex readOpenOccIndex(const std::filesystem::path& json);
void writeOpenOccIndex(const std::filesystem::path& json, const OpenOccIndex& index);
// Reads one entry of an index, resolving its paths.
OccupancyVolume readOpenOccV1Entry(const std::filesystem::path& index_json, const OpenOccIndex& index,
                                   const OpenOccIndexEntry& entry);

// ---- any format ----
// Detects the format from the path: a folder or .json (OpenOcc v1 index, first entry), a
// `_occ.npy` file (OpenOcc v1, looking for an index JSON beside it for the grid), or an .npz
// (Occ3D when it has mask_camera, else OpenOcc v2).
OccupancyVolume readOccupancyFile(const std::filesystem::path& path, OccFormat* detected = nullptr);

}  // namespace occloop
