#pragma once
// A cost volume: one cost map per trajectory step on a (possibly coarser) copy of the BEV grid,
// ST-P3's learned cost volume. A CostVolumeModel predicts it from a planning input (the learned
// one lives in planning/gru, the only planning code with torch, and is registered by
// registerLearnedCostVolume()); the `learned_volume` cost term reads it from the CostContext.
//
// ST-P3 (cost.py, Cost_Volume): the map of step k is read at the pose's own cell, the truncated
// (p - grid origin) / cell size clipped to the grid (a pose off the grid reads the border cell),
// clamped to [0, 1000], multiplied by the factor (100) and the product clamped to [0, 100].

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/grid/voxel_grid.hpp"
#include "core/registry/registry.hpp"

namespace occloop {

struct PlanningInput;

struct CostVolume {
  BevGridSpec grid;  // the planning input's BEV grid
  int downsample = 1;  // the maps' cells are downsample x downsample cells of `grid`
  int steps = 0;
  std::vector<float> values;  // [k][row][col] at (grid.ny / downsample) x (grid.nx / downsample)

  int cols() const { return grid.nx / downsample; }
  int rows() const { return grid.ny / downsample; }
  // Flat index (row * cols + col) of the map cell holding (x, y): ST-P3's truncate-and-clip rule.
  int cellOf(double x, double y) const;
  float at(int step, int cell) const { return values[static_cast<std::size_t>(step) * rows() * cols() + cell]; }
  // Throws std::invalid_argument when the sizes do not agree (steps, grid divisible by downsample).
  void validate() const;
};

class CostVolumeModel {
 public:
  virtual ~CostVolumeModel() = default;
  virtual std::string name() const = 0;
  virtual CostVolume predict(const PlanningInput& input) const = 0;
};

std::vector<std::string> costVolumeModelNames();  // the registered ones and "none"

// Which model gives the planner its cost volume: "none", or a registered model with its checkpoint.
struct CostVolumeSpec {
  std::string name = "none";
  std::string checkpoint;  // learned: the model trained by occloop train-gru (cost_volume.train)
  template <class A>
  void visit(A& a) {
    a.named("name", name, "cost volume model", costVolumeModelNames());
    a("checkpoint", checkpoint);
  }
};

using CostVolumeModelFactory = std::function<std::unique_ptr<CostVolumeModel>(const CostVolumeSpec& spec)>;
Registry<CostVolumeModelFactory>& costVolumeModelRegistry();
// Null for "none"; throws std::invalid_argument for an unknown name (listing the known ones).
std::unique_ptr<CostVolumeModel> makeCostVolumeModel(const CostVolumeSpec& spec);

}  // namespace occloop
