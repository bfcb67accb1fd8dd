#pragma once
// Predicted BEV segmentation as `occloop infer` writes it and the pred_segmentation source reads
// it: <dir>/<scene>/<token>.npz with float32 (H, W) members drivable_area, lane_divider, vehicle,
// pedestrian (probabilities, row y, column x, in the model's frame), and <dir>/index.json:
//               {"format": "occloop_bev_segmentation", "frame": "lidar", "layers": [...],
//                "grid": {"min": [x, y], "resolution": r, "dims": [nx, ny]},
//                "samples": {token: {"scene", "file", "ego_from_frame": 4 x 4 row-major}}}.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/geometry/transform.hpp"
#include "core/grid/voxel_grid.hpp"

namespace occloop {

inline constexpr const char* kBevSegmentationFormat = "occloop_bev_segmentation";
// The layers of the model's segmentation head, in its channel order.
inline const std::vector<std::string>& bevSegmentationLayers() {
  static const std::vector<std::string> layers = {"drivable_area", "lane_divider", "vehicle", "pedestrian"};
  return layers;
}

struct BevSegmentationEntry {
  std::string scene;
  std::filesystem::path file;  // relative to the index's folder
  SE3 ego_from_frame;
};

struct BevSegmentationIndex {
  BevGridSpec grid;
  std::string frame = "lidar";
  std::vector<std::string> layers;
  std::map<std::string, BevSegmentationEntry> samples;  // by sample token
};

void writeBevSegmentationIndex(const std::filesystem::path& json, const BevSegmentationIndex& index);
// Throws FormatError naming the file and key for a malformed index.
BevSegmentationIndex readBevSegmentationIndex(const std::filesystem::path& json);

// One sample's layers `names` (each ny * nx floats, row y, column x), read from the index's folder;
// FormatError naming the file and member for a missing member, a shape other than the index
// grid's, or a non-finite value.
std::vector<std::vector<float>> readBevSegmentationLayers(const std::filesystem::path& index_json,
                                                          const BevSegmentationIndex& index,
                                                          const BevSegmentationEntry& entry,
                                                          const std::vector<std::string>& names);

}  // namespace occloop
