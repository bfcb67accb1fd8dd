#pragma once
// The route a logged scene's ego drove, shared by the closed loop on logs (its route and progress)
// and the open loop's `samples.route: logged` (the route centreline a route-following planner, the
// PDM-like one or the lane-keeping variant, needs to plan on a log).

#include <Eigen/Core>

#include <vector>

#include "core/formats/nuscenes/dataset.hpp"
#include "core/geometry/transform.hpp"

namespace occloop {

// How far the route goes on past the log's end, straight along the last heading (m): an ego at the
// logged end has not completed it, and a planner at a late key frame still sees a route ahead.
inline constexpr double kRouteBeyondLog = 30.0;

// The LIDAR_TOP sample_data of a scene's samples from its first key frame to its last, sweeps
// included (following `next`); the key frames alone where the chain is broken.
std::vector<const nuscenes::SampleData*> lidarChain(const nuscenes::Dataset& ds,
                                                    const std::vector<const nuscenes::Sample*>& samples);

// The global x, y of the ego origin at each pose (points within 1 mm of the previous merged), then
// kRouteBeyondLog m on along the last pose's heading. Needs at least one pose.
std::vector<Eigen::Vector2d> loggedRoute(const std::vector<SE3>& global_from_ego);

// A route as a planner sees it (Route::centreline): the world-frame centre line from 5 m behind
// to 60 m ahead of arc length `s_m`, at 2 m steps, in the ego frame. The closed loop's view of
// its route, and the open loop's of the logged one (from the ego origin's projection onto it).
std::vector<Eigen::Vector2d> routeWindow(const std::vector<Eigen::Vector2d>& route, double s_m, const SE3& ego_from_world);

}  // namespace occloop
