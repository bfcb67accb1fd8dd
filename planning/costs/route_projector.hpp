#pragma once
// A route centre line (ego frame) for many projections (the route cost terms'): each candidate's
// poses are searched from the segment of its previous pose, moving to a neighbour while that one
// is nearer (poses move along the route, so a search takes a few steps instead of every segment).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace occloop {

class RouteProjector {
 public:
  // An angle in [-pi, pi] (float, as the projections are).
  static float wrapAngle(float a) {
    constexpr float kPi = static_cast<float>(M_PI), kTwoPi = static_cast<float>(2 * M_PI);
    while (a > kPi) a -= kTwoPi;
    while (a < -kPi) a += kTwoPi;
    return a;
  }
  explicit RouteProjector(const std::vector<Eigen::Vector2d>& line) {
    double arc = 0.0;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
      const Eigen::Vector2d d = line[i + 1] - line[i];
      if (d.squaredNorm() < 1e-12) continue;  // repeated vertices
      seg_.push_back({static_cast<float>(line[i].x()), static_cast<float>(line[i].y()), static_cast<float>(d.x()),
                      static_cast<float>(d.y()), static_cast<float>(1.0 / d.squaredNorm()),
                      static_cast<float>(std::atan2(d.y(), d.x())), static_cast<float>(arc)});
      arc += d.norm();
    }
  }
  bool empty() const { return seg_.empty(); }
  // The segment nearest to the origin (where every candidate starts).
  int start() const {
    int best = 0;
    float best_d = INFINITY;
    for (int i = 0; i < static_cast<int>(seg_.size()); ++i) {
      const float d = distance2(i, 0.f, 0.f);
      if (d < best_d) best_d = d, best = i;
    }
    return best;
  }
  // Signed lateral offset (left positive) and heading error of a pose; `segment` is the search's
  // start and, on return, the segment found.
  void project(float x, float y, float yaw, int& segment, float& lateral, float& heading_error) const {
    float d = distance2(segment, x, y);
    for (bool moved = true; moved;) {
      moved = false;
      for (const int next : {segment + 1, segment - 1}) {
        if (next < 0 || next >= static_cast<int>(seg_.size())) continue;
        const float dn = distance2(next, x, y);
        if (dn < d) d = dn, segment = next, moved = true;
      }
    }
    const Segment& s = seg_[segment];
    const float cross = s.dx * (y - s.y) - s.dy * (x - s.x);
    lateral = std::copysign(std::sqrt(d), cross);
    heading_error = wrapAngle(yaw - s.heading);
  }
  // Arc length along the line (from its first vertex) of a point's projection onto `segment`.
  float arcLength(int segment, float x, float y) const {
    const Segment& s = seg_[segment];
    const float t = std::clamp(((x - s.x) * s.dx + (y - s.y) * s.dy) * s.inv_len2, 0.f, 1.f);
    return s.arc + t * length(segment);
  }
  int segments() const { return static_cast<int>(seg_.size()); }
  float length(int segment) const { return std::sqrt(1.f / seg_[segment].inv_len2); }
  float heading(int segment) const { return seg_[segment].heading; }
  float startArc(int segment) const { return seg_[segment].arc; }

 private:
  struct Segment {
    float x, y, dx, dy, inv_len2, heading, arc;  // arc: arc length at the segment's start
  };
  float distance2(int i, float x, float y) const {
    const Segment& s = seg_[i];
    const float t = std::clamp(((x - s.x) * s.dx + (y - s.y) * s.dy) * s.inv_len2, 0.f, 1.f);
    const float ex = x - (s.x + t * s.dx), ey = y - (s.y + t * s.dy);
    return ex * ex + ey * ey;
  }
  std::vector<Segment> seg_;
};

}  // namespace occloop
