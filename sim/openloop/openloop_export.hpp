#pragma once
// `occloop openloop --export DIR`: what the metrics consumed, for scoring with other toolkits, as
// DIR/<row>/<sample token>.npz with plan and gt (6 x 3: x, y, yaw in the ego frame of the key
// frame), plan_lidar and gt_lidar (6 x 2: LiDAR-origin tracks in the LiDAR frame), obstacles
// (6 x 200 x 200 uint8, the GT box occupancy of each future step in the LiDAR frame, [step][j][i]
// with i along x) and command (0 left, 1 forward, 2 right). To score with ST-P3's PlanningMetric,
// pass plan_lidar / gt_lidar as its trajectories and obstacles[:, :, ::-1] as its segmentation (its
// columns run along -x); UniAD's takes obstacles as they are.

#include <filesystem>
#include <string>

#include "planning/metrics/open_loop_metrics.hpp"
#include "sim/openloop/sample_builder.hpp"

namespace occloop {

// `metric` holds the row's plan and the box GT it was scored against.
void exportSample(const std::filesystem::path& dir, const std::string& row, const OpenLoopSample& sample,
                  const OpenLoopMetricInput& metric);

}  // namespace occloop
