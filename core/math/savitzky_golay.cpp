#include "core/math/savitzky_golay.hpp"

#include <Eigen/Dense>
#include <stdexcept>
#include <string>

namespace occloop {
namespace {

// The deriv-th derivative at x = at of the least-squares polynomial through (j, y[first + j]),
// j = 0 .. window - 1.
double fitAt(const std::vector<double>& y, int first, int window, int poly_order, int deriv, double at) {
  Eigen::MatrixXd a(window, poly_order + 1);
  Eigen::VectorXd b(window);
  for (int j = 0; j < window; ++j) {
    const double x = j - at;  // centred on the evaluation point: the derivative is one coefficient
    double p = 1.0;
    for (int k = 0; k <= poly_order; ++k, p *= x) a(j, k) = p;
    b(j) = y[static_cast<std::size_t>(first + j)];
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(b);
  if (deriv > poly_order) return 0.0;
  double factorial = 1.0;
  for (int k = 2; k <= deriv; ++k) factorial *= k;
  return factorial * c(deriv);
}

}  // namespace

std::vector<double> savitzkyGolay(const std::vector<double>& y, int window, int poly_order, int deriv, double delta) {
  const int n = static_cast<int>(y.size());
  if (poly_order < 0 || window <= poly_order || window > n || deriv < 0 || !(delta > 0)) {
    throw std::invalid_argument("savitzkyGolay: needs 0 <= poly_order (" + std::to_string(poly_order) + ") < window (" +
                                std::to_string(window) + ") <= samples (" + std::to_string(n) + "), deriv >= 0, delta > 0");
  }
  double scale = 1.0;
  for (int k = 0; k < deriv; ++k) scale /= delta;
  const int half = window / 2;
  const double centre = 0.5 * (window - 1);  // within a window; an even window's lies between samples
  std::vector<double> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    double v;
    if (i < half) {
      v = fitAt(y, 0, window, poly_order, deriv, i);
    } else if (i >= n - half) {
      v = fitAt(y, n - window, window, poly_order, deriv, i - (n - window));
    } else {
      v = fitAt(y, i - (window - 1) / 2, window, poly_order, deriv, centre);
    }
    out[static_cast<std::size_t>(i)] = v * scale;
  }
  return out;
}

}  // namespace occloop
