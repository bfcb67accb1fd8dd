#pragma once
// Trajectories and plans. A trajectory holds the future poses at t = dt, 2 dt, ... (the current
// pose, the origin, is implicit), in the ego frame of the current key frame.

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "core/config/horizon.hpp"

namespace occloop {

struct TrajectoryPoint {
  double t = 0.0;  // s
  double x = 0.0, y = 0.0, yaw = 0.0;
  double v = 0.0;  // m/s
};

struct Trajectory {
  std::vector<TrajectoryPoint> points;
  std::size_t size() const { return points.size(); }
  bool allFinite() const;
  Eigen::Vector2d xy(std::size_t k) const { return {points[k].x, points[k].y}; }
};

// Candidate trajectories as arrays (n candidates x steps poses), the layout the cost terms scan.
struct CandidateSet {
  int steps = Horizon::kStp3Steps;
  double dt = Horizon::kStp3Dt;
  std::vector<float> x, y, yaw, v;  // n * steps, candidate-major
  std::vector<float> initial_speed;  // n: the speed at t = 0 of each candidate

  int size() const { return steps > 0 ? static_cast<int>(x.size()) / steps : 0; }
  void resize(int n) {
    x.assign(static_cast<std::size_t>(n) * steps, 0.f);
    y = yaw = v = x;
    initial_speed.assign(n, 0.f);
  }
  int index(int c, int k) const { return c * steps + k; }
  Trajectory trajectory(int c) const;
  void append(const Trajectory& t, float v0);
  // The candidates `ids` as a set of their own, in that order.
  CandidateSet subset(const std::vector<int>& ids) const;
};

// Per-candidate costs broken down by term (after weighting and normalization), for inspection.
struct CostBreakdown {
  std::vector<std::string> terms;
  std::vector<std::vector<float>> values;  // [term][candidate]
  std::vector<float> total;                // [candidate]
  std::vector<double> term_ms;             // [term] evaluation time (ms), prefix sums included
  int scored = 0;                          // candidates with every term scored (pruning: fewer)
};

struct Plan {
  Trajectory trajectory;       // the output (refined when a refiner ran)
  Trajectory selected;         // the argmin candidate before refinement
  int chosen = -1;             // index into candidates; -1 for planners without candidates
  CandidateSet candidates;
  std::vector<int> allowed;    // candidate indices the command allowed
  CostBreakdown costs;
  std::map<std::string, double> timings_ms;
};

}  // namespace occloop
