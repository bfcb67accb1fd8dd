#pragma once
// Pinhole camera with the nuScenes conventions: camera frame x right, y down, z forward;
// `camera_intrinsic` is the 3x3 K of the undistorted image.

#include <Eigen/Core>
#include <optional>

#include "core/geometry/transform.hpp"

namespace occloop {

struct PinholeCamera {
  Eigen::Matrix3d intrinsic = Eigen::Matrix3d::Identity();
  int width = 1600;
  int height = 900;
  SE3 ego_from_camera;  // the calibrated_sensor transform

  // Pixel (u, v) and depth of a point in the camera frame; nullopt when depth <= min_depth.
  struct Projection {
    Eigen::Vector2d pixel;
    double depth;
  };
  std::optional<Projection> project(const Eigen::Vector3d& p_camera, double min_depth = 1e-3) const;
  bool inImage(const Eigen::Vector2d& pixel) const {
    return pixel.x() >= 0 && pixel.y() >= 0 && pixel.x() < width && pixel.y() < height;
  }
  // Unit ray in the camera frame through the pixel (u, v).
  Eigen::Vector3d rayThrough(const Eigen::Vector2d& pixel) const;
  // The same camera with the image scaled by `factor` (e.g. 0.5 for OccNet's input size).
  PinholeCamera scaled(double factor) const;
};

}  // namespace occloop
