#pragma once
// The field's open-loop planning metrics (reference.md section 5), by convention name:
//   stp3   L2@T = mean over steps 1..2T of the per-step L2; Col@T = mean over steps 1..2T of
//          1[the ego box hits a GT obstacle cell and the GT trajectory's own box does not]
//   uniad  the value at step 2T alone (same per-step definitions)
//   any    collision@T = any collision up to T, with the ego box rotated with the pose
// stp3 and uniad score trajectories of the LiDAR origin in the current LiDAR frame with the ego
// box unrotated and centred 0.5 m ahead of the LiDAR origin; `any` scores the rear-axle poses in
// the ego frame with the rotated footprint. GT obstacles are BEV occupancy layers per future step.

#include <string>
#include <vector>

#include "core/geometry/transform.hpp"
#include "core/grid/voxel_grid.hpp"
#include "planning/core/trajectory.hpp"
#include "planning/costs/footprint.hpp"

namespace occloop {

struct OpenLoopMetricInput {
  Trajectory plan;  // ego frame of the current key frame, steps at 0.5 s
  Trajectory gt;    // same frame and steps
  // GT obstacle occupancy per future step k (t = (k + 1) * 0.5 s), on `grid` in the EGO frame.
  BevGridSpec grid = BevGridSpec::stp3();
  std::vector<std::vector<float>> obstacles;
  // The same obstacles rasterized on `grid` in the current LIDAR frame (the stp3 / uniad metric
  // grid); when empty, those conventions look the ego-frame layers up instead.
  std::vector<std::vector<float>> obstacles_lidar;
  SE3 ego_from_lidar;  // for the stp3 / uniad frame
};

struct StepMetrics {
  std::vector<double> l2;            // per step (m)
  std::vector<bool> collision;       // per step, convention's ego box, GT-self-collision excluded
  std::vector<bool> gt_collides;     // per step, the GT trajectory's own box hits an obstacle
};

// Per-step values under a convention ("stp3" | "uniad" | "any").
StepMetrics stepMetrics(const OpenLoopMetricInput& in, const std::string& convention,
                        const EgoFootprint& footprint = {});

// The convention's value at horizon T seconds (1, 2, 3) from per-step values.
double l2At(const StepMetrics& m, double horizon_s, const std::string& convention, double dt = 0.5);
double collisionAt(const StepMetrics& m, double horizon_s, const std::string& convention, double dt = 0.5);

// The trajectory of the LiDAR origin in the current LiDAR frame (x right, y forward for nuScenes).
std::vector<Eigen::Vector2d> lidarOriginTrack(const Trajectory& ego_frame, const SE3& ego_from_lidar);

}  // namespace occloop
