#include "sim/sensors/camera_render.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/classes/class_tables.hpp"

namespace occloop {
namespace {

// Material colours (RGB 0-1): what a camera sees, not the paper's visualisation colours.
Eigen::Vector3f materialColor(std::uint8_t label, int part) {
  using namespace openocc;
  Eigen::Vector3f c;
  switch (label) {
    case kDriveableSurface: c = {0.27f, 0.27f, 0.29f}; break;
    case kSidewalk: c = {0.62f, 0.60f, 0.57f}; break;
    case kTerrain: c = {0.36f, 0.42f, 0.22f}; break;
    case kOtherFlat: c = {0.50f, 0.48f, 0.42f}; break;
    case kManmade: c = {0.72f, 0.66f, 0.56f}; break;
    case kVegetation: c = {0.18f, 0.42f, 0.16f}; break;
    case kTrafficCone: c = {0.95f, 0.45f, 0.08f}; break;
    case kBarrier: c = {0.85f, 0.80f, 0.75f}; break;
    case kPedestrian: {
      // Clothing: a colour per person, kept away from the asphalt's grey.
      static const Eigen::Vector3f kClothes[] = {{0.85f, 0.20f, 0.20f}, {0.20f, 0.35f, 0.85f}, {0.90f, 0.80f, 0.20f},
                                                 {0.90f, 0.90f, 0.90f}, {0.20f, 0.65f, 0.30f}, {0.75f, 0.40f, 0.75f}};
      c = kClothes[static_cast<unsigned>(part * 2654435761u >> 8) % 6];
      break;
    }
    default: {
      // Vehicles: a paint colour per object.
      static const Eigen::Vector3f kPaint[] = {{0.80f, 0.10f, 0.10f}, {0.90f, 0.90f, 0.92f}, {0.10f, 0.10f, 0.12f},
                                               {0.15f, 0.25f, 0.60f}, {0.55f, 0.57f, 0.60f}, {0.85f, 0.70f, 0.20f}};
      c = kPaint[static_cast<unsigned>(part * 2654435761u >> 8) % 6];
    }
  }
  if (label == kManmade || label == kVegetation) {
    const float v = 0.85f + 0.3f * static_cast<float>((static_cast<unsigned>(part) * 2246822519u >> 20) % 100) / 100.f;
    c *= v;
  }
  return c;
}

}  // namespace

CameraImages renderCamera(const RayScene& scene, const PinholeCamera& cam, const SE3& world_from_camera,
                          double max_range_m) {
  const int w = cam.width, h = cam.height;
  CameraImages out;
  out.rgb = ImageRGB(w, h);
  out.depth.assign(static_cast<std::size_t>(w) * h, 0.f);
  out.semantic.assign(static_cast<std::size_t>(w) * h, 255);
  const Eigen::Matrix3d R = world_from_camera.rotationMatrix();
  const Eigen::Vector3d o = world_from_camera.translation();
  const Eigen::Vector3f sun = Eigen::Vector3f(0.45f, 0.3f, 0.84f).normalized();
  const Eigen::Vector3f sky_top(0.35f, 0.55f, 0.85f), sky_horizon(0.78f, 0.84f, 0.90f);
  tbb::parallel_for(0, h, [&](int v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d d = R * cam.rayThrough({u + 0.5, v + 0.5});
      const auto hit = scene.cast(o, d, max_range_m);
      const float up = static_cast<float>(std::clamp(d.z(), 0.0, 1.0));
      const Eigen::Vector3f sky = sky_horizon + (sky_top - sky_horizon) * std::sqrt(up);
      Eigen::Vector3f color = sky;
      const std::size_t px = static_cast<std::size_t>(v) * w + u;
      if (hit) {
        Eigen::Vector3f base = materialColor(hit->label, hit->part);
        if (hit->part < 0) {
          // Ground texture: a faint pattern by position so that motion and depth can be learned.
          const Eigen::Vector3d g = o + hit->distance * d;
          base *= 0.9f + 0.1f * static_cast<float>(std::sin(1.7 * g.x()) * std::sin(1.3 * g.y()));
        }
        const float lambert = std::max(0.f, hit->normal.dot(sun));
        const float fog = static_cast<float>(std::exp(-hit->distance / 250.0));
        color = fog * (base * (0.35f + 0.65f * lambert)) + (1 - fog) * sky;
        out.depth[px] = static_cast<float>(hit->distance * d.dot(R.col(2)));  // z-depth
        out.semantic[px] = hit->label;
      }
      for (int k = 0; k < 3; ++k) {
        out.rgb.at(u, v)[k] = static_cast<std::uint8_t>(std::clamp(color[k] * 255.f, 0.f, 255.f));
      }
    }
  });
  return out;
}

}  // namespace occloop
