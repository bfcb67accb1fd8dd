#pragma once
// Charts for reports: horizontal grouped bars with interval whiskers, a labelled scatter plot, and
// line charts of series over time.
// Missing values (NaN) are drawn as "n/a".

#include <string>
#include <vector>

#include "core/image/canvas.hpp"
#include "core/image/image.hpp"

namespace occloop {

struct BarSeries {
  std::string name;
  Rgb color;
  std::vector<double> value, lo, hi;  // per category; lo/hi may be empty (no whiskers)
};

ImageRGB barChart(const std::string& title, const std::string& axis_label, const std::vector<std::string>& categories,
                  const std::vector<BarSeries>& series, int width = 1100);

struct ScatterPoint {
  std::string label;
  double x, y;
  Rgb color{40, 90, 200};
  std::string group;  // listed in the legend with its colour
};

ImageRGB scatterPlot(const std::string& title, const std::string& x_label, const std::string& y_label,
                     const std::vector<ScatterPoint>& points, int width = 900, int height = 700);

struct LineSeries {
  std::string name;
  Rgb color{40, 90, 200};
  std::vector<double> x, y;     // a NaN breaks the line
  std::vector<double> markers;  // x values marked by a vertical red line (e.g. collisions)
};

ImageRGB lineChart(const std::string& title, const std::string& x_label, const std::string& y_label,
                   const std::vector<LineSeries>& series, int width = 900, int height = 320);

}  // namespace occloop
