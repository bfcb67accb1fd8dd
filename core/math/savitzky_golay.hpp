#pragma once
// The Savitzky-Golay filter as scipy.signal.savgol_filter computes it in its default mode
// ("interp"), which nuPlan's comfort metrics use on an episode's ego states: each output is the
// least-squares polynomial of degree `poly_order` over a window of `window` samples, or its
// `deriv`-th derivative (divided by delta^deriv), evaluated at the window's centre; an even window
// is centred half a sample after its output (scipy's convolution), and the first and last
// window / 2 outputs come from the polynomial fitted to the first or last full window.

#include <vector>

namespace occloop {

// Throws std::invalid_argument unless 0 <= poly_order < window <= y.size() and delta > 0.
std::vector<double> savitzkyGolay(const std::vector<double>& y, int window, int poly_order, int deriv = 0,
                                  double delta = 1.0);

}  // namespace occloop
