#pragma once
// What a perception source knows of the scene at one key frame, in the ego frame of that key frame
// (x forward, y left, origin at the rear-axle midpoint). Every representation is optional: a box
// source fills `boxes`, an occupancy source `occupancy`, a segmentation source `segmentation`;
// the map layers come from the dataset or world where one exists.

#include <optional>
#include <vector>

#include "core/config/horizon.hpp"
#include "core/geometry/box.hpp"
#include "core/geometry/transform.hpp"
#include "core/grid/occupancy_volume.hpp"
#include "core/grid/voxel_grid.hpp"

namespace occloop {

// The height band above the road (ego frame, m) in which occupancy counts as an obstacle for the
// ego when squeezed to BEV: the occupancy rasterizer's default and gt_segmentation_occupancy's.
inline constexpr double kBevObstacleZMin = 0.1, kBevObstacleZMax = 2.0;

// BEV rasters on one grid. `obstacle` holds one layer per future step t = k * dt (k = 0..steps-1),
// values in [0, 1] (probabilities or 0/1); `drivable` and `lane_divider` are single layers.
// Cell (i, j) of a layer is at index j * nx + i (BevGridSpec::flatIndex).
struct BevSegmentation {
  BevGridSpec grid;
  int steps = Horizon::kStp3Steps + 1;
  double dt = Horizon::kStp3Dt;
  std::vector<float> obstacle;                // steps * nx * ny
  std::optional<std::vector<float>> drivable;  // nx * ny
  std::optional<std::vector<float>> lane_divider;
};

// Static map layers rasterized in the ego frame (from a map expansion or the synthetic world).
struct MapRaster {
  BevGridSpec grid;
  std::vector<float> drivable;      // 1 = drivable
  std::vector<float> lane_divider;  // 1 = a divider line passes the cell
  // 1 = a virtual wall (the stop line of a red light ahead): an obstacle for every planner, not
  // for the collision metrics. Empty where there is none (always in the logs).
  std::vector<float> stop_wall;
};

// The representations of a SceneEstimate (the map aside): what a source fills and what a
// rasterizer reads.
enum class EstimatePart { boxes, occupancy, segmentation };

inline const char* estimatePartName(EstimatePart part) {
  switch (part) {
    case EstimatePart::boxes: return "boxes";
    case EstimatePart::occupancy: return "occupancy";
    case EstimatePart::segmentation: return "segmentation";
  }
  return "?";
}

struct EstimatedParts {
  bool boxes = false, occupancy = false, segmentation = false;
  bool has(EstimatePart part) const {
    return part == EstimatePart::boxes ? boxes : part == EstimatePart::occupancy ? occupancy : segmentation;
  }
};

struct SceneEstimate {
  std::vector<Box3D> boxes;                 // ego frame, velocities in the ego frame (NaN = unknown)
  std::optional<OccupancyVolume> occupancy;  // in its own frame...
  SE3 ego_from_occupancy;                   // ...mapped into the ego frame by this transform
  std::optional<BevSegmentation> segmentation;
  std::optional<MapRaster> map;
};

}  // namespace occloop
