#include "core/geometry/transform.hpp"

#include <cmath>

namespace occloop {

Eigen::Quaterniond quaternionFromWxyz(const std::array<double, 4>& wxyz) {
  Eigen::Quaterniond q(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
  const double n = q.norm();
  if (n > 0.0) q.coeffs() /= n;
  return q;
}

std::array<double, 4> quaternionToWxyz(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

double wrapAngle(double angle) {
  double a = std::remainder(angle, 2.0 * M_PI);  // in [-pi, pi]
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

double yawOf(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x_axis = q * Eigen::Vector3d::UnitX();
  return std::atan2(x_axis.y(), x_axis.x());
}

Eigen::Quaterniond quaternionFromYaw(double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
}

SE3::SE3(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation)
    : rotation_(rotation.normalized()), translation_(translation) {}

SE3::SE3(const Eigen::Isometry3d& iso) : rotation_(iso.rotation()), translation_(iso.translation()) {
  rotation_.normalize();
}

SE3 SE3::fromNuScenes(const std::array<double, 3>& translation, const std::array<double, 4>& wxyz) {
  return SE3(quaternionFromWxyz(wxyz), Eigen::Vector3d(translation[0], translation[1], translation[2]));
}

Eigen::Matrix4d SE3::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotationMatrix();
  m.topRightCorner<3, 1>() = translation_;
  return m;
}

Eigen::Isometry3d SE3::isometry() const {
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = rotationMatrix();
  iso.translation() = translation_;
  return iso;
}

SE3 SE3::inverse() const {
  const Eigen::Quaterniond inv = rotation_.conjugate();
  return SE3(inv, -(inv * translation_));
}

SE3 SE3::operator*(const SE3& other) const {
  return SE3(rotation_ * other.rotation_, rotation_ * other.translation_ + translation_);
}

Eigen::Matrix3Xd SE3::transformPoints(const Eigen::Matrix3Xd& points) const {
  return (rotationMatrix() * points).colwise() + translation_;
}

SE2 SE3::toSE2() const { return SE2(translation_.x(), translation_.y(), yaw()); }

bool SE3::isApprox(const SE3& other, double tol) const {
  return (translation_ - other.translation_).norm() <= tol &&
         rotation_.angularDistance(other.rotation_) <= tol;
}

SE2::SE2(double x, double y, double yaw) : x_(x), y_(y), yaw_(wrapAngle(yaw)) {}

Eigen::Matrix2d SE2::rotationMatrix() const {
  const double c = std::cos(yaw_), s = std::sin(yaw_);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

SE2 SE2::inverse() const {
  const Eigen::Vector2d t = -(rotationMatrix().transpose() * translation());
  return SE2(t.x(), t.y(), -yaw_);
}

SE2 SE2::operator*(const SE2& other) const {
  const Eigen::Vector2d t = rotationMatrix() * other.translation() + translation();
  return SE2(t.x(), t.y(), yaw_ + other.yaw_);
}

Eigen::Vector2d SE2::operator*(const Eigen::Vector2d& p) const { return rotationMatrix() * p + translation(); }

SE3 SE2::toSE3(double z) const { return SE3(quaternionFromYaw(yaw_), Eigen::Vector3d(x_, y_, z)); }

}  // namespace occloop
