#include "core/geometry/polyline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace occloop {

std::vector<double> arcLengths(const std::vector<Eigen::Vector2d>& line) {
  std::vector<double> s(line.size(), 0.0);
  for (std::size_t k = 1; k < line.size(); ++k) s[k] = s[k - 1] + (line[k] - line[k - 1]).norm();
  return s;
}

double polylineLength(const std::vector<Eigen::Vector2d>& line) {
  double s = 0;
  for (std::size_t k = 1; k < line.size(); ++k) s += (line[k] - line[k - 1]).norm();
  return s;
}

PolylinePoint projectOntoPolyline(const std::vector<Eigen::Vector2d>& line, const Eigen::Vector2d& p) {
  const std::vector<double> s = arcLengths(line);
  if (line.size() < 2 || s.back() <= 0) throw std::invalid_argument("polyline: fewer than two distinct vertices");
  PolylinePoint best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < line.size(); ++k) {
    const Eigen::Vector2d a = line[k - 1], d = line[k] - a;
    const double len2 = d.squaredNorm();
    if (len2 <= 0) continue;
    const double u = std::clamp((p - a).dot(d) / len2, 0.0, 1.0);
    const Eigen::Vector2d q = a + u * d;
    const double d2 = (p - q).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      const Eigen::Vector2d dir = d / std::sqrt(len2);
      best.s = s[k - 1] + u * std::sqrt(len2);
      best.xy = q;
      best.heading = std::atan2(dir.y(), dir.x());
      best.lateral = dir.x() * (p - q).y() - dir.y() * (p - q).x();
    }
  }
  return best;
}

PolylinePoint pointAtArcLength(const std::vector<Eigen::Vector2d>& line, double target) {
  return pointAtArcLength(line, arcLengths(line), target);
}

PolylinePoint pointAtArcLength(const std::vector<Eigen::Vector2d>& line, const std::vector<double>& s, double target) {
  if (s.size() != line.size()) throw std::invalid_argument("polyline: arc lengths of another line");
  if (line.size() < 2 || s.back() <= 0) throw std::invalid_argument("polyline: fewer than two distinct vertices");
  std::size_t k = 1;
  while (k + 1 < line.size() && (s[k] < target || s[k] <= s[k - 1])) ++k;
  while (k > 1 && s[k] <= s[k - 1]) --k;
  const Eigen::Vector2d a = line[k - 1], d = line[k] - a;
  const double len = d.norm();
  const double u = len > 0 ? (target - s[k - 1]) / len : 0.0;  // beyond [0, 1] past either end
  PolylinePoint out;
  out.s = target;
  out.xy = a + u * d;
  out.heading = std::atan2(d.y(), d.x());
  return out;
}

}  // namespace occloop
