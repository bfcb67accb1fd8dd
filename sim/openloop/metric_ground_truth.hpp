#pragma once
// What the open-loop metrics score a sample's plans against, built once per sample for every row:
// the GT box obstacles of each future step (ego and LiDAR frame), the exact occupancy's obstacles
// moved by flow (the occupancy-based collision), the obstacles that vehicle + pedestrian boxes
// leave out, and whether the expert's own path passes within 2 m of one.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "planning/metrics/open_loop_metrics.hpp"
#include "planning/raster/rasterizer.hpp"
#include "sim/openloop/sample_builder.hpp"

namespace occloop {

struct MetricGroundTruth {
  OpenLoopMetricInput boxes;      // GT boxes of the metric's classes; `plan` is set per row
  bool has_occupancy = false;     // the sample has an exact volume: the occupancy metrics exist
  OpenLoopMetricInput occupancy;  // the exact occupancy's obstacle layers (full classes)
  OpenLoopMetricInput invisible;  // occupancy cells more than a cell from every GT box cell
  bool expert_exposed = false;    // the expert passes within 2 m of a box-invisible obstacle
};

// `metric_classes`: vehicle_pedestrian (ST-P3) or vehicle (UniAD). The inputs' `plan` is left empty.
MetricGroundTruth metricGroundTruth(const OpenLoopSample& sample, const std::string& metric_classes);

// One plan's per-step metrics as the fields of its results line: l2, col_stp3 (ST-P3's obj_box_col),
// col_stp3_point (its obj_col), col_stp3_exact, col_uniad and col_any (box GT),
// and where the sample has an exact volume col_occ, col_invisible, col_occ_any and exposed. Sets
// every input's `plan` to `plan` (no copy of the layers per row).
nlohmann::json scorePlan(MetricGroundTruth& gt, const Trajectory& plan);

// Occupancy cells of `occupancy` more than a cell away from every set cell of `boxes` (same grid).
std::vector<float> boxInvisibleCells(const std::vector<float>& occupancy, const std::vector<float>& boxes,
                                     const BevGridSpec& grid);

}  // namespace occloop
