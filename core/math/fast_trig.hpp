#pragma once
// sin and cos together for the planner's hot loops: range reduction to [-pi/4, pi/4] and
// minimax polynomials, accurate to about 1e-15 relative for |x| < 1e5 (no libm call per pose).

#include <cmath>

namespace occloop {

inline void fastSinCos(double x, double& s, double& c) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kPio2Hi = 1.57079632673412561417;  // pi/2 split for an exact reduction
  constexpr double kPio2Lo = 6.07710050650619224932e-11;
  constexpr double kRound = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
  const double k = (x * kTwoOverPi + kRound) - kRound;
  const double r = (x - k * kPio2Hi) - k * kPio2Lo;
  const double r2 = r * r;
  // Taylor/minimax coefficients of sin and cos on [-pi/4, pi/4].
  const double sr = r + r * r2 * (-1.66666666666666324348e-01 +
                                  r2 * (8.33333333332248946124e-03 +
                                        r2 * (-1.98412698298579493134e-04 +
                                              r2 * (2.75573137070700676789e-06 +
                                                    r2 * (-2.50507602534068634195e-08 + r2 * 1.58969099521155010221e-10)))));
  const double cr = 1.0 - 0.5 * r2 +
                    r2 * r2 * (4.16666666666666019037e-02 +
                               r2 * (-1.38888888888741095749e-03 +
                                     r2 * (2.48015872894767294178e-05 +
                                           r2 * (-2.75573143513906633035e-07 +
                                                 r2 * (2.08757232129817482790e-09 + r2 * -1.13596475577881948265e-11)))));
  switch (static_cast<int>(k) & 3) {
    case 0: s = sr; c = cr; break;
    case 1: s = cr; c = -sr; break;
    case 2: s = -sr; c = -cr; break;
    default: s = -cr; c = sr; break;
  }
}

// fastSinCos of every element, cast to float; vectorised (AVX2, four at a time) where the CPU has
// it, with the same operations as the scalar function, so the results are the same on every CPU.
void fastSinCosBatch(const float* x, float* s, float* c, int n);

}  // namespace occloop
