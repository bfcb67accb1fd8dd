#include "core/viz/bev_render.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/classes/class_tables.hpp"
#include "core/vehicle/vehicle_params.hpp"

namespace occloop {

Rgb colorOfCategory(const std::string& category) {
  if (auto label = openOccLabelOfCategory(category)) return openocc::kColors[*label];
  return {150, 150, 150};
}

Rgb heightColor(double t) {
  // A piecewise-linear blue -> cyan -> green -> yellow -> red ramp.
  t = std::clamp(t, 0.0, 1.0);
  static const std::array<std::array<double, 3>, 5> kStops = {
      {{48, 18, 160}, {30, 170, 230}, {60, 200, 90}, {240, 210, 40}, {220, 40, 30}}};
  const double s = t * (kStops.size() - 1);
  const int i = std::min(static_cast<int>(s), static_cast<int>(kStops.size()) - 2);
  const double f = s - i;
  Rgb c;
  for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>(kStops[i][k] * (1 - f) + kStops[i + 1][k] * f);
  return c;
}

void drawBevBoxes(Canvas& canvas, const BevView& view, const std::vector<Box3D>& boxes, double width) {
  for (const Box3D& b : boxes) {
    const auto c = b.bevCorners();
    std::vector<Eigen::Vector2d> px;
    for (int i = 0; i < 4; ++i) px.push_back(view.toPixel(c.col(i)));
    const Rgb color = colorOfCategory(b.category);
    canvas.fillPolygon(px, color, 0.25);
    canvas.polyline(px, color, width, true);
    // Heading: centre to the middle of the front edge.
    const Eigen::Vector2d front = 0.5 * (c.col(0) + c.col(3));
    canvas.line(view.toPixel(b.center.head<2>()), view.toPixel(front), color, width);
  }
}

void drawBevDecorations(Canvas& canvas, const BevView& view, const std::string& title) {
  // Ego: the vehicle's box ahead of the rear axle, +x forward.
  const VehicleParams& vehicle = egoVehicle();
  Box3D ego;
  ego.size = {vehicle.length, vehicle.width, vehicle.height};
  ego.center = {vehicle.center_ahead_of_rear_axle, 0.0, 0.0};
  const auto c = ego.bevCorners();
  std::vector<Eigen::Vector2d> px;
  for (int i = 0; i < 4; ++i) px.push_back(view.toPixel(c.col(i)));
  canvas.fillPolygon(px, {20, 20, 20}, 0.9);
  canvas.polyline(px, {255, 255, 255}, 1.0, true);
  // Scale bar of 10 m, bottom left.
  const double len = 10.0 * view.pixels_per_m;
  const double y = canvas.height() - 16;
  canvas.fillRect(12, y - 18, len + 16, 26, {255, 255, 255}, 0.8);
  canvas.line({20, y}, {20 + len, y}, {0, 0, 0}, 3.0);
  canvas.text(20, y - 6, "10 m", {0, 0, 0}, 12);
  if (!title.empty()) {
    const double w = canvas.textWidth(title, 14, true);
    canvas.fillRect(8, 6, w + 12, 22, {255, 255, 255}, 0.8);
    canvas.text(14, 22, title, {0, 0, 0}, 14, true);
  }
}

ImageRGB renderOccupancyBev(const OccupancyVolume& volume, const std::vector<Box3D>& boxes,
                            const OccupancyBevOptions& options, const std::string& title) {
  const VoxelGridSpec& spec = volume.spec();
  const int ppv = std::max(1, options.pixels_per_voxel);
  const int w = spec.dims.y() * ppv, h = spec.dims.x() * ppv;
  ImageRGB img(w, h, {40, 40, 40});
  const std::uint8_t free = volume.freeLabel();
  for (int x = 0; x < spec.dims.x(); ++x) {
    for (int y = 0; y < spec.dims.y(); ++y) {
      int top = -1;
      for (int z = spec.dims.z() - 1; z >= 0; --z) {
        if (volume.label(x, y, z) != free) {
          top = z;
          break;
        }
      }
      if (top < 0) continue;
      std::uint8_t label = volume.label(x, y, top);
      if (volume.scheme() == ClassScheme::Occ3D) {
        label = occ3dToOpenOcc(label).value_or(openocc::kFree);
      }
      Rgb c = label == openocc::kFree ? Rgb{120, 120, 120} : openocc::kColors[label];
      if (options.shade_by_height) {
        const double s = 0.55 + 0.45 * (top + 1.0) / spec.dims.z();
        for (auto& ch : c) ch = static_cast<std::uint8_t>(ch * s);
      }
      // +x up, +y left.
      const int px0 = (spec.dims.y() - 1 - y) * ppv, py0 = (spec.dims.x() - 1 - x) * ppv;
      for (int dy = 0; dy < ppv; ++dy) {
        for (int dx = 0; dx < ppv; ++dx) img.set(px0 + dx, py0 + dy, c);
      }
    }
  }
  Canvas canvas(img);
  // The view of this picture: metric from the grid, centred on its middle.
  BevView view;
  view.pixels_per_m = ppv / spec.voxel_size.x();
  view.half_range_m = 0.5 * spec.dims.x() * spec.voxel_size.x();
  const Eigen::Vector2d centre = spec.min.head<2>() + 0.5 * spec.voxel_size.head<2>().cwiseProduct(
                                                                  spec.dims.head<2>().cast<double>());
  std::vector<Box3D> shifted = boxes;
  for (auto& b : shifted) b.center.head<2>() -= centre;
  drawBevBoxes(canvas, view, shifted);
  drawBevDecorations(canvas, view, title);
  return canvas.toImage();
}

ImageRGB renderLidarBev(const Eigen::Matrix3Xf& points, const std::vector<Box3D>& boxes,
                        const LidarBevOptions& options, const std::string& title) {
  const BevView& view = options.view;
  const int n = view.size();
  ImageRGB img(n, n, {15, 15, 20});
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Eigen::Vector2d px = view.toPixel(points.col(i).head<2>().cast<double>());
    const int u = static_cast<int>(px.x()), v = static_cast<int>(px.y());
    if (u < 0 || v < 0 || u >= n || v >= n) continue;
    const double t = (points(2, i) - options.z_min) / (options.z_max - options.z_min);
    const Rgb c = heightColor(t);
    img.set(u, v, c);
    img.set(u + 1, v, c);
    img.set(u, v + 1, c);
    img.set(u + 1, v + 1, c);
  }
  Canvas canvas(img);
  // Range rings every 10 m.
  for (double r = 10; r < view.half_range_m; r += 10) {
    canvas.circle(view.toPixel({0, 0}), r * view.pixels_per_m, {90, 90, 90}, false, 0.6);
  }
  drawBevBoxes(canvas, view, boxes);
  drawBevDecorations(canvas, view, title);
  return canvas.toImage();
}

int drawBoxesOnImage(ImageRGB& image, const PinholeCamera& camera, const std::vector<Box3D>& boxes,
                     double line_width) {
  static const int kEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                    {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  constexpr double kNear = 0.1;
  Canvas canvas(image);
  int centres_inside = 0;
  for (const Box3D& b : boxes) {
    if (auto c = camera.project(b.center, 1.0); c && camera.inImage(c->pixel)) ++centres_inside;
    const auto corners = b.corners();
    const Rgb color = colorOfCategory(b.category);
    for (const auto& e : kEdges) {
      Eigen::Vector3d p = corners.col(e[0]), q = corners.col(e[1]);
      if (p.z() < kNear && q.z() < kNear) continue;
      // Clip the edge at the near plane.
      if (p.z() < kNear) p = q + (p - q) * ((q.z() - kNear) / (q.z() - p.z()));
      if (q.z() < kNear) q = p + (q - p) * ((p.z() - kNear) / (p.z() - q.z()));
      const auto pp = camera.project(p, kNear * 0.5), qq = camera.project(q, kNear * 0.5);
      if (!pp || !qq) continue;
      const bool front = (e[0] < 4 && e[1] < 4);
      canvas.line(pp->pixel, qq->pixel, color, front ? line_width * 1.5 : line_width);
    }
  }
  image = canvas.toImage();
  return centres_inside;
}

}  // namespace occloop
