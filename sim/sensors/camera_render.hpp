#pragma once
// Camera images by ray casting: every pixel's ray hits the world (or the sky); its colour is the
// material colour of what it hits (per class, varied per object), lit by a sun and an ambient
// term, faded into haze with distance, the ground textured by position. Optional depth (m) and
// semantic (OpenOcc label, 255 = sky) images come from the same rays.

#include <vector>

#include "core/geometry/camera.hpp"
#include "core/image/image.hpp"
#include "sim/sensors/ray_caster.hpp"

namespace occloop {

struct CameraImages {
  ImageRGB rgb;
  std::vector<float> depth;            // width * height, 0 = sky
  std::vector<std::uint8_t> semantic;  // width * height
};

// `camera` (already scaled to the output size) with `world_from_camera`.
CameraImages renderCamera(const RayScene& scene, const PinholeCamera& camera, const SE3& world_from_camera,
                          double max_range_m = 150.0);

}  // namespace occloop
