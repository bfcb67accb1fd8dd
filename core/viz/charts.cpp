#include "core/viz/charts.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace occloop {
namespace {

// A "nice" axis maximum: 1, 2 or 5 times a power of ten at or above v.
double niceMax(double v) {
  if (!(v > 0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= v) return m * p;
  }
  return 10 * p;
}

std::string tick(double v) { return fmt::format("{:g}", std::abs(v) < 1e-12 ? 0.0 : v); }

}  // namespace

ImageRGB barChart(const std::string& title, const std::string& axis_label, const std::vector<std::string>& categories,
                  const std::vector<BarSeries>& series, int width) {
  const double bar_h = 14, group_gap = 10, top = 60, bottom = 50;
  const double group_h = bar_h * std::max<std::size_t>(1, series.size()) + group_gap;
  const int height = static_cast<int>(top + bottom + group_h * categories.size());
  Canvas c(width, height);
  double label_w = 0;
  for (const auto& cat : categories) label_w = std::max(label_w, c.textWidth(cat, 12));
  const double left = std::min(label_w + 20, 0.55 * width), right = width - 30.0;
  double vmax = 0;
  for (const auto& s : series) {
    for (std::size_t i = 0; i < s.value.size(); ++i) {
      if (std::isfinite(s.value[i])) vmax = std::max(vmax, s.value[i]);
      if (i < s.hi.size() && std::isfinite(s.hi[i])) vmax = std::max(vmax, s.hi[i]);
    }
  }
  vmax = niceMax(vmax);
  const auto xOf = [&](double v) { return left + (right - left) * std::clamp(v / vmax, 0.0, 1.0); };
  c.text(10, 22, title, {20, 20, 20}, 16, true);
  // Legend.
  double lx = 10;
  for (const auto& s : series) {
    c.fillRect(lx, 34, 12, 12, s.color);
    c.text(lx + 16, 45, s.name, {40, 40, 40}, 12);
    lx += 16 + c.textWidth(s.name, 12) + 20;
  }
  // Grid and ticks.
  const double plot_bottom = height - bottom;
  for (int t = 0; t <= 5; ++t) {
    const double v = vmax * t / 5, x = xOf(v);
    c.line({x, top - 4}, {x, plot_bottom}, {220, 220, 220}, 1.0);
    const std::string s = tick(v);
    c.text(x - 0.5 * c.textWidth(s, 11), plot_bottom + 16, s, {60, 60, 60}, 11);
  }
  c.text(0.5 * (left + right) - 0.5 * c.textWidth(axis_label, 12), plot_bottom + 36, axis_label, {40, 40, 40}, 12);
  for (std::size_t g = 0; g < categories.size(); ++g) {
    const double y0 = top + g * group_h;
    c.text(left - 10 - c.textWidth(categories[g], 12), y0 + 0.5 * (group_h - group_gap) + 4, categories[g], {30, 30, 30}, 12);
    for (std::size_t k = 0; k < series.size(); ++k) {
      const BarSeries& s = series[k];
      const double y = y0 + k * bar_h;
      const double v = g < s.value.size() ? s.value[g] : std::nan("");
      if (!std::isfinite(v)) {
        c.text(left + 4, y + bar_h - 3, "n/a", {150, 150, 150}, 10);
        continue;
      }
      c.fillRect(left, y + 1, xOf(v) - left, bar_h - 2, s.color);
      if (g < s.lo.size() && g < s.hi.size() && std::isfinite(s.lo[g]) && std::isfinite(s.hi[g])) {
        const double ym = y + 0.5 * bar_h;
        c.line({xOf(s.lo[g]), ym}, {xOf(s.hi[g]), ym}, {20, 20, 20}, 1.2);
        c.line({xOf(s.lo[g]), ym - 4}, {xOf(s.lo[g]), ym + 4}, {20, 20, 20}, 1.2);
        c.line({xOf(s.hi[g]), ym - 4}, {xOf(s.hi[g]), ym + 4}, {20, 20, 20}, 1.2);
      }
    }
  }
  c.line({left, top - 4}, {left, plot_bottom}, {80, 80, 80}, 1.0);
  return c.toImage();
}

namespace {

// The axes of an x-y chart: value ranges padded by 8%, grid lines, tick labels, axis labels.
class PlotFrame {
 public:
  PlotFrame(const std::vector<Eigen::Vector2d>& values, double left, double right, double top, double bottom)
      : left_(left), right_(right), top_(top), bottom_(bottom) {
    bool first = true;
    for (const auto& v : values) {
      if (!std::isfinite(v.x()) || !std::isfinite(v.y())) continue;
      if (first) {
        x_lo_ = x_hi_ = v.x();
        y_lo_ = y_hi_ = v.y();
        first = false;
      }
      x_lo_ = std::min(x_lo_, v.x()), x_hi_ = std::max(x_hi_, v.x());
      y_lo_ = std::min(y_lo_, v.y()), y_hi_ = std::max(y_hi_, v.y());
    }
    // A range of one value spans that value +- 1 (the ticks stay round: one epoch at x = 1 reads
    // 0 ... 2); any other is padded by 8% each side.
    const auto widen = [](double& lo, double& hi) {
      const double pad = hi - lo < 1e-6 ? 1.0 : 0.08 * (hi - lo);
      lo -= pad;
      hi += pad;
    };
    widen(x_lo_, x_hi_);
    widen(y_lo_, y_hi_);
  }
  Eigen::Vector2d toPx(double x, double y) const {
    return {left_ + (x - x_lo_) / (x_hi_ - x_lo_) * (right_ - left_), bottom_ - (y - y_lo_) / (y_hi_ - y_lo_) * (bottom_ - top_)};
  }
  void draw(Canvas& c, const std::string& x_label, const std::string& y_label) const {
    for (int t = 0; t <= 5; ++t) {
      const double x = x_lo_ + (x_hi_ - x_lo_) * t / 5, y = y_lo_ + (y_hi_ - y_lo_) * t / 5;
      const Eigen::Vector2d a = toPx(x, y_lo_), b = toPx(x_lo_, y);
      c.line({a.x(), top_}, {a.x(), bottom_}, {225, 225, 225});
      c.line({left_, b.y()}, {right_, b.y()}, {225, 225, 225});
      const std::string sx = fmt::format("{:.3g}", x), sy = fmt::format("{:.3g}", y);
      c.text(a.x() - 0.5 * c.textWidth(sx, 11), bottom_ + 16, sx, {60, 60, 60}, 11);
      c.text(left_ - 8 - c.textWidth(sy, 11), b.y() + 4, sy, {60, 60, 60}, 11);
    }
    c.line({left_, bottom_}, {right_, bottom_}, {80, 80, 80});
    c.line({left_, top_}, {left_, bottom_}, {80, 80, 80});
    c.text(0.5 * (left_ + right_) - 0.5 * c.textWidth(x_label, 12), bottom_ + 40, x_label, {40, 40, 40}, 12);
    c.text(10, top_ - 12, y_label, {40, 40, 40}, 12);
  }

 private:
  double left_, right_, top_, bottom_;
  double x_lo_ = 0, x_hi_ = 0, y_lo_ = 0, y_hi_ = 0;
};

void legend(Canvas& c, const std::vector<std::pair<std::string, Rgb>>& entries) {
  double lx = 200;  // one line above the plot, right of the axis label
  for (const auto& [name, color] : entries) {
    c.circle({lx, 40}, 5, color);
    c.text(lx + 9, 44, name, {30, 30, 30}, 12);
    lx += 30 + c.textWidth(name, 12);
  }
}

}  // namespace

ImageRGB scatterPlot(const std::string& title, const std::string& x_label, const std::string& y_label,
                     const std::vector<ScatterPoint>& points, int width, int height) {
  Canvas c(width, height);
  std::vector<Eigen::Vector2d> values;
  for (const auto& p : points) values.emplace_back(p.x, p.y);
  const PlotFrame frame(values, 70, width - 30.0, 70, height - 60.0);
  c.text(10, 24, title, {20, 20, 20}, 16, true);
  frame.draw(c, x_label, y_label);
  // Legend: one entry per group, in order of appearance.
  std::vector<std::pair<std::string, Rgb>> groups;
  for (const auto& p : points) {
    if (p.group.empty()) continue;
    if (std::none_of(groups.begin(), groups.end(), [&](const auto& g) { return g.first == p.group; })) {
      groups.emplace_back(p.group, p.color);
    }
  }
  legend(c, groups);
  for (const auto& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    const Eigen::Vector2d q = frame.toPx(p.x, p.y);
    c.circle(q, 5, p.color);
    c.text(q.x() + 8, q.y() - 6, p.label, {30, 30, 30}, 11);
  }
  return c.toImage();
}

ImageRGB lineChart(const std::string& title, const std::string& x_label, const std::string& y_label,
                   const std::vector<LineSeries>& series, int width, int height) {
  Canvas c(width, height);
  std::vector<Eigen::Vector2d> values;
  for (const auto& s : series) {
    for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) values.emplace_back(s.x[k], s.y[k]);
  }
  const PlotFrame frame(values, 70, width - 30.0, 70, height - 60.0);
  c.text(10, 24, title, {20, 20, 20}, 16, true);
  frame.draw(c, x_label, y_label);
  std::vector<std::pair<std::string, Rgb>> entries;
  for (const auto& s : series) {
    entries.emplace_back(s.name, s.color);
    std::vector<Eigen::Vector2d> run;  // a NaN breaks the line
    const auto flush = [&] {
      if (run.size() >= 2) c.polyline(run, s.color, 2.0);
      if (run.size() == 1) c.circle(run[0], 2, s.color);
      run.clear();
    };
    for (std::size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) {
        flush();
        continue;
      }
      run.push_back(frame.toPx(s.x[k], s.y[k]));
    }
    flush();
    for (double m : s.markers) {
      const Eigen::Vector2d a = frame.toPx(m, 0);
      c.line({a.x(), 70}, {a.x(), height - 60.0}, {200, 30, 30}, 2.0);
    }
  }
  legend(c, entries);
  return c.toImage();
}

}  // namespace occloop
