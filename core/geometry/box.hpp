#pragma once
// Oriented 3-D boxes, the annotation type of every dataset the project reads.
//
// size() is (length along the box's x, width along y, height along z). nuScenes stores sizes as
// [w, l, h]; convert with Box3D::sizeFromNuScenes / sizeToNuScenes, never by hand.

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>

#include "core/geometry/transform.hpp"

namespace occloop {

struct Box3D {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // length, width, height (m)
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  // Velocity in the same frame as the box (m/s); NaN where unknown (as the nuScenes devkit).
  Eigen::Vector3d velocity = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  std::string category;  // nuScenes category name, e.g. "vehicle.car"
  std::string token;     // annotation token, or empty
  std::string instance;  // instance token, or empty

  double length() const { return size.x(); }
  double width() const { return size.y(); }
  double height() const { return size.z(); }
  double yaw() const { return yawOf(rotation); }
  bool hasVelocity() const { return velocity.allFinite(); }

  static Eigen::Vector3d sizeFromNuScenes(const std::array<double, 3>& wlh) { return {wlh[1], wlh[0], wlh[2]}; }
  static std::array<double, 3> sizeToNuScenes(const Eigen::Vector3d& lwh) { return {lwh.y(), lwh.x(), lwh.z()}; }

  // The pose of the box frame (x forward along the length) in the frame the box is expressed in.
  SE3 pose() const { return SE3(rotation, center); }

  // The eight corners as columns, in the devkit's order: the four of the front face (+x) first,
  // starting at (+l/2, +w/2, +h/2), then the rear face in the same order.
  Eigen::Matrix<double, 3, 8> corners() const;

  // Ground-plane footprint as 4 corners counter-clockwise, starting front-left.
  Eigen::Matrix<double, 2, 4> bevCorners() const;

  // Inclusive bounds, like the devkit's points_in_box.
  bool contains(const Eigen::Vector3d& p) const;

  // The same box expressed in another frame: `target_from_current` maps this box's frame into it.
  Box3D transformed(const SE3& target_from_current) const;
};

}  // namespace occloop
