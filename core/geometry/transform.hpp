#pragma once
// Rigid transforms in 3-D (SE3) and on the ground plane (SE2).
//
// Naming: a transform called `a_from_b` maps coordinates expressed in frame b into frame a,
// so `global_from_lidar = global_from_ego * ego_from_lidar`.
// Quaternions are read and written in the order w, x, y, z (nuScenes and OpenOcc files).
// Yaw is the rotation about +z, counter-clockwise from +x, in radians, wrapped to (-pi, pi].

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace occloop {

Eigen::Quaterniond quaternionFromWxyz(const std::array<double, 4>& wxyz);
std::array<double, 4> quaternionToWxyz(const Eigen::Quaterniond& q);

// Yaw of the rotated x axis projected on the ground plane (the nuScenes devkit's quaternion_yaw).
double yawOf(const Eigen::Quaterniond& q);
Eigen::Quaterniond quaternionFromYaw(double yaw);
double wrapAngle(double angle);

class SE2;

class SE3 {
 public:
  SE3() = default;
  SE3(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation);
  explicit SE3(const Eigen::Isometry3d& iso);

  // From the nuScenes fields: translation [x, y, z] and rotation [w, x, y, z].
  static SE3 fromNuScenes(const std::array<double, 3>& translation, const std::array<double, 4>& wxyz);

  const Eigen::Quaterniond& rotation() const { return rotation_; }
  const Eigen::Vector3d& translation() const { return translation_; }
  Eigen::Matrix3d rotationMatrix() const { return rotation_.toRotationMatrix(); }
  Eigen::Matrix4d matrix() const;
  Eigen::Isometry3d isometry() const;
  double yaw() const { return yawOf(rotation_); }

  SE3 inverse() const;
  SE3 operator*(const SE3& other) const;
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return rotation_ * p + translation_; }
  // Transforms each column of a 3 x N matrix.
  Eigen::Matrix3Xd transformPoints(const Eigen::Matrix3Xd& points) const;
  Eigen::Vector3d rotate(const Eigen::Vector3d& v) const { return rotation_ * v; }

  // The ground-plane part: (x, y, yaw).
  SE2 toSE2() const;

  bool isApprox(const SE3& other, double tol = 1e-9) const;

 private:
  Eigen::Quaterniond rotation_{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d translation_{Eigen::Vector3d::Zero()};
};

class SE2 {
 public:
  SE2() = default;
  SE2(double x, double y, double yaw);

  double x() const { return x_; }
  double y() const { return y_; }
  double yaw() const { return yaw_; }
  Eigen::Vector2d translation() const { return {x_, y_}; }
  Eigen::Matrix2d rotationMatrix() const;

  SE2 inverse() const;
  SE2 operator*(const SE2& other) const;
  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const;
  // Lifts to 3-D with z = 0 (or the given height).
  SE3 toSE3(double z = 0.0) const;

 private:
  double x_ = 0.0, y_ = 0.0, yaw_ = 0.0;
};

}  // namespace occloop
