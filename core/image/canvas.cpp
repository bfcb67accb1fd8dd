#include "core/image/canvas.hpp"

#include <cairo.h>

#include <cstring>
#include <stdexcept>

namespace occloop {

struct Canvas::Impl {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  ~Impl() {
    if (cr) cairo_destroy(cr);
    if (surface) cairo_surface_destroy(surface);
  }
};

namespace {
void setColor(cairo_t* cr, Rgb c, double alpha) {
  cairo_set_source_rgba(cr, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, alpha);
}

cairo_surface_t* surfaceFrom(const ImageRGB& image) {
  cairo_surface_t* s = cairo_image_surface_create(CAIRO_FORMAT_RGB24, image.width, image.height);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) throw std::runtime_error("cairo: cannot create surface");
  cairo_surface_flush(s);
  unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int y = 0; y < image.height; ++y) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = image.at(x, y);
      row[x] = (0xffu << 24) | (std::uint32_t(p[0]) << 16) | (std::uint32_t(p[1]) << 8) | p[2];
    }
  }
  cairo_surface_mark_dirty(s);
  return s;
}
}  // namespace

Canvas::Canvas(int width, int height, Rgb background) : Canvas(ImageRGB(width, height, background)) {}

Canvas::Canvas(const ImageRGB& background)
    : impl_(std::make_unique<Impl>()), width_(background.width), height_(background.height) {
  impl_->surface = surfaceFrom(background);
  impl_->cr = cairo_create(impl_->surface);
  cairo_set_line_join(impl_->cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(impl_->cr, CAIRO_LINE_CAP_ROUND);
}

Canvas::~Canvas() = default;

void Canvas::line(Eigen::Vector2d a, Eigen::Vector2d b, Rgb color, double width, double alpha) {
  polyline({a, b}, color, width, false, alpha);
}

void Canvas::polyline(const std::vector<Eigen::Vector2d>& pts, Rgb color, double width, bool closed, double alpha) {
  if (pts.size() < 2) return;
  cairo_t* cr = impl_->cr;
  cairo_new_path(cr);
  cairo_move_to(cr, pts[0].x(), pts[0].y());
  for (std::size_t i = 1; i < pts.size(); ++i) cairo_line_to(cr, pts[i].x(), pts[i].y());
  if (closed) cairo_close_path(cr);
  setColor(cr, color, alpha);
  cairo_set_line_width(cr, width);
  cairo_stroke(cr);
}

void Canvas::fillPolygon(const std::vector<Eigen::Vector2d>& pts, Rgb color, double alpha) {
  if (pts.size() < 3) return;
  cairo_t* cr = impl_->cr;
  cairo_new_path(cr);
  cairo_move_to(cr, pts[0].x(), pts[0].y());
  for (std::size_t i = 1; i < pts.size(); ++i) cairo_line_to(cr, pts[i].x(), pts[i].y());
  cairo_close_path(cr);
  setColor(cr, color, alpha);
  cairo_fill(cr);
}

void Canvas::fillRect(double x, double y, double w, double h, Rgb color, double alpha) {
  cairo_t* cr = impl_->cr;
  cairo_new_path(cr);
  cairo_rectangle(cr, x, y, w, h);
  setColor(cr, color, alpha);
  cairo_fill(cr);
}

void Canvas::circle(Eigen::Vector2d c, double radius, Rgb color, bool filled, double alpha) {
  cairo_t* cr = impl_->cr;
  cairo_new_path(cr);
  cairo_arc(cr, c.x(), c.y(), radius, 0, 2 * M_PI);
  setColor(cr, color, alpha);
  if (filled) {
    cairo_fill(cr);
  } else {
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
  }
}

void Canvas::text(double x, double y, const std::string& s, Rgb color, double size, bool bold) {
  cairo_t* cr = impl_->cr;
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  setColor(cr, color, 1.0);
  cairo_move_to(cr, x, y);
  cairo_show_text(cr, s.c_str());
}

double Canvas::textWidth(const std::string& s, double size, bool bold) {
  cairo_t* cr = impl_->cr;
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  return ext.x_advance;
}

void Canvas::blit(const ImageRGB& image, double x, double y, double scale) {
  cairo_surface_t* src = surfaceFrom(image);
  cairo_t* cr = impl_->cr;
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_scale(cr, scale, scale);
  cairo_set_source_surface(cr, src, 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr), scale >= 1.0 ? CAIRO_FILTER_NEAREST : CAIRO_FILTER_GOOD);
  cairo_paint(cr);
  cairo_restore(cr);
  cairo_surface_destroy(src);
}

ImageRGB Canvas::toImage() const {
  cairo_surface_flush(impl_->surface);
  ImageRGB out(width_, height_);
  const unsigned char* data = cairo_image_surface_get_data(impl_->surface);
  const int stride = cairo_image_surface_get_stride(impl_->surface);
  for (int y = 0; y < height_; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::size_t>(y) * stride);
    for (int x = 0; x < width_; ++x) {
      std::uint8_t* p = out.at(x, y);
      p[0] = (row[x] >> 16) & 0xff;
      p[1] = (row[x] >> 8) & 0xff;
      p[2] = row[x] & 0xff;
    }
  }
  return out;
}

}  // namespace occloop
