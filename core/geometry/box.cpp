#include "core/geometry/box.hpp"

namespace occloop {

Eigen::Matrix<double, 3, 8> Box3D::corners() const {
  static const double kSx[8] = {1, 1, 1, 1, -1, -1, -1, -1};
  static const double kSy[8] = {1, -1, -1, 1, 1, -1, -1, 1};
  static const double kSz[8] = {1, 1, -1, -1, 1, 1, -1, -1};
  Eigen::Matrix<double, 3, 8> local;
  for (int i = 0; i < 8; ++i) {
    local.col(i) = Eigen::Vector3d(kSx[i] * size.x(), kSy[i] * size.y(), kSz[i] * size.z()) * 0.5;
  }
  return (rotation.toRotationMatrix() * local).colwise() + center;
}

Eigen::Matrix<double, 2, 4> Box3D::bevCorners() const {
  const double heading = yaw();
  const Eigen::Vector2d ax(std::cos(heading), std::sin(heading));
  const Eigen::Vector2d ay(-ax.y(), ax.x());
  const Eigen::Vector2d c = center.head<2>();
  const double hl = 0.5 * size.x(), hw = 0.5 * size.y();
  Eigen::Matrix<double, 2, 4> out;
  out.col(0) = c + hl * ax + hw * ay;  // front-left
  out.col(1) = c - hl * ax + hw * ay;  // rear-left
  out.col(2) = c - hl * ax - hw * ay;  // rear-right
  out.col(3) = c + hl * ax - hw * ay;  // front-right
  return out;
}

bool Box3D::contains(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d local = rotation.conjugate() * (p - center);
  const Eigen::Vector3d half = 0.5 * size;
  return std::abs(local.x()) <= half.x() && std::abs(local.y()) <= half.y() && std::abs(local.z()) <= half.z();
}

Box3D Box3D::transformed(const SE3& target_from_current) const {
  Box3D out = *this;
  out.center = target_from_current * center;
  out.rotation = (target_from_current.rotation() * rotation).normalized();
  if (hasVelocity()) out.velocity = target_from_current.rotate(velocity);
  return out;
}

}  // namespace occloop
