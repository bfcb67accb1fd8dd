#pragma once
// The field's open-loop planning metrics (reference.md section 5), by convention name:
//   stp3        ST-P3's PlanningMetric, sample by sample: L2@T = mean over steps 1..2T of the
//               per-step L2; Col@T = mean over steps 1..2T of 1[the ego box hits a GT obstacle
//               cell and the GT trajectory's own box does not], with the box tested as ST-P3 does
//               (below); the point metric (obj_col) tests the pose's own cell
//   stp3_exact  the same averages with the exact box: every cell whose centre lies in the
//               unrotated box at the pose (no truncation, off-grid cells dropped)
//   uniad       UniAD's PlanningMetric, the value at step 2T alone; its grid rule is ST-P3's with
//               the lateral axis not negated (UniAD's update() negates x once more)
//   any         collision@T = any collision up to T, with the ego box rotated with the pose
//
// ST-P3's box test (evaluate_single_coll): a fixed pattern of cells, the ego box (shifted 0.5 m
// forward) drawn once at the grid's origin with skimage.draw.polygon in grid units (p - bx) / dx,
// bx the first cell's centre; each pose adds its offset traj / dx to the pattern and truncates
// (towards zero) the sum, so the footprint lags the exact one by up to a cell; indices are clipped
// to the grid (a pose far ahead is tested against the border row). Rows run forward, columns
// along -x (ST-P3's evaluate_coll negates x) or +x (UniAD). Its point metric truncates
// (p - bx) / dx of the pose itself and drops poses off the grid.
//
// stp3, stp3_exact and uniad score trajectories of the LiDAR origin in the current LiDAR frame
// (x right, y forward) with the ego box unrotated; `any` scores the rear-axle poses in the ego
// frame with the rotated footprint. GT obstacles are BEV occupancy layers per future step.

#include <string>
#include <vector>

#include "core/config/horizon.hpp"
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
  // per step, stp3 / uniad: the pose's own cell is an obstacle (ST-P3's obj_col), GT-self-collision
  // excluded; empty for the other conventions
  std::vector<bool> point_collision;
};

// The convention names stepMetrics() knows.
const std::vector<std::string>& metricConventions();

// Per-step values under a convention (one of metricConventions()).
StepMetrics stepMetrics(const OpenLoopMetricInput& in, const std::string& convention,
                        const EgoFootprint& footprint = {});

// The convention's value at horizon T seconds (1, 2, 3) from per-step values.
double l2At(const StepMetrics& m, double horizon_s, const std::string& convention, double dt = Horizon::kStp3Dt);
double collisionAt(const StepMetrics& m, double horizon_s, const std::string& convention, double dt = Horizon::kStp3Dt);

// The trajectory of the LiDAR origin in the current LiDAR frame (x right, y forward for nuScenes).
std::vector<Eigen::Vector2d> lidarOriginTrack(const Trajectory& ego_frame, const SE3& ego_from_lidar);

// ST-P3's footprint pattern: the cells (row forward, column lateral, in grid units of `grid`,
// whose first cell has index 0) that skimage.draw.polygon gives for the ego box shifted 0.5 m
// forward: a cell is in when its centre lies inside the box or on its edge, and cells of negative
// index are left out. 32 cells for the nuScenes ego on the 0.5 m grid.
std::vector<Eigen::Vector2i> stp3FootprintPattern(const EgoFootprint& footprint, const BevGridSpec& grid);

// skimage.draw.polygon: the integer points (r, c) with r, c >= 0 inside or on the edge of the
// polygon of vertices (rows[k], cols[k]) (ray crossing after O'Rourke, vertices within 1e-12).
std::vector<Eigen::Vector2i> polygonCells(const std::vector<double>& rows, const std::vector<double>& cols);

}  // namespace occloop
