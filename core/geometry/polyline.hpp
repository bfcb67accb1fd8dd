#pragma once
// Positions along a 2-D polyline (a route's centre line, a reference path): arc lengths, the
// nearest point with its signed lateral offset (left positive), and the point at an arc length
// (straight on past either end).

#include <Eigen/Core>
#include <vector>

namespace occloop {

struct PolylinePoint {
  double s = 0.0;        // arc length from the first vertex
  double lateral = 0.0;  // signed distance of the query point, left of the direction of travel positive
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double heading = 0.0;  // of the segment
};

std::vector<double> arcLengths(const std::vector<Eigen::Vector2d>& line);
double polylineLength(const std::vector<Eigen::Vector2d>& line);  // 0 for fewer than two vertices
// Throws std::invalid_argument for a polyline of fewer than two distinct vertices.
PolylinePoint projectOntoPolyline(const std::vector<Eigen::Vector2d>& line, const Eigen::Vector2d& p);
PolylinePoint pointAtArcLength(const std::vector<Eigen::Vector2d>& line, double s);
// The same with the line's arc lengths given (arcLengths(line)), for many points on one line.
PolylinePoint pointAtArcLength(const std::vector<Eigen::Vector2d>& line, const std::vector<double>& arcs, double s);

}  // namespace occloop
