#pragma once
// Vector drawing (anti-aliased lines, polygons, circles, text) onto an ImageRGB, with cairo.
// Coordinates are pixels, x right, y down.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "core/image/image.hpp"

namespace occloop {

class Canvas {
 public:
  explicit Canvas(int width, int height, Rgb background = {255, 255, 255});
  explicit Canvas(const ImageRGB& background);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

  void line(Eigen::Vector2d a, Eigen::Vector2d b, Rgb color, double width = 1.0, double alpha = 1.0);
  void polyline(const std::vector<Eigen::Vector2d>& points, Rgb color, double width = 1.0, bool closed = false,
                double alpha = 1.0);
  void fillPolygon(const std::vector<Eigen::Vector2d>& points, Rgb color, double alpha = 1.0);
  void fillRect(double x, double y, double w, double h, Rgb color, double alpha = 1.0);
  void circle(Eigen::Vector2d center, double radius, Rgb color, bool filled = true, double alpha = 1.0);
  // Text with its baseline starting at (x, y); size in pixels.
  void text(double x, double y, const std::string& s, Rgb color, double size = 12.0, bool bold = false);
  double textWidth(const std::string& s, double size = 12.0, bool bold = false);
  // Copies a raster in with its top-left corner at (x, y), optionally scaled.
  void blit(const ImageRGB& image, double x, double y, double scale = 1.0);

  ImageRGB toImage() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace occloop
