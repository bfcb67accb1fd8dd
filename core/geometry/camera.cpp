#include "core/geometry/camera.hpp"

#include <cmath>

namespace occloop {

std::optional<PinholeCamera::Projection> PinholeCamera::project(const Eigen::Vector3d& p, double min_depth) const {
  if (!(p.z() > min_depth)) return std::nullopt;
  const Eigen::Vector3d h = intrinsic * p;
  return Projection{Eigen::Vector2d(h.x() / h.z(), h.y() / h.z()), p.z()};
}

Eigen::Vector3d PinholeCamera::rayThrough(const Eigen::Vector2d& pixel) const {
  return (intrinsic.inverse() * Eigen::Vector3d(pixel.x(), pixel.y(), 1.0)).normalized();
}

PinholeCamera PinholeCamera::scaled(double factor) const {
  PinholeCamera out = *this;
  out.intrinsic.topRows<2>() *= factor;
  out.width = static_cast<int>(std::lround(width * factor));
  out.height = static_cast<int>(std::lround(height * factor));
  return out;
}

}  // namespace occloop
