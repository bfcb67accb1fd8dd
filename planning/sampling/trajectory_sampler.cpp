#include "planning/sampling/trajectory_sampler.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <stdexcept>

#include "core/geometry/polyline.hpp"
#include "core/math/fast_trig.hpp"
#include "core/math/fast_trig_avx2.hpp"
#include "core/math/random.hpp"

namespace occloop {

double initialCurvature(const EgoState& ego, double steering_to_curvature) {
  if (ego.steering_angle) return steering_to_curvature * *ego.steering_angle;
  if (std::abs(ego.speed) < 0.5) return 0.0;
  return ego.yaw_rate / ego.speed;
}

namespace {

// Position along a circle of curvature k after arc length s from the origin, heading 0:
// (sin(k s) / k, (1 - cos(k s)) / k), by series where k s is small (no cancellation).
void circlePoint(double k, double s, double& x, double& y) {
  const double phi = k * s;
  if (std::abs(phi) < 1e-3) {
    const double p2 = phi * phi;
    x = s * (1.0 - p2 / 6.0);
    y = s * phi * (0.5 - p2 / 24.0);
    return;
  }
  double sn, cs;
  fastSinCos(phi, sn, cs);
  x = sn / k;
  y = (1.0 - cs) / k;
}

}  // namespace

namespace {

constexpr int kNodes = 24;  // clothoid integration nodes (see clothoidPoints)
constexpr double kC6 = 1.0 / 6.0, kC12 = 1.0 / 12.0, kC20 = 1.0 / 20.0, kC30 = 1.0 / 30.0, kC42 = 1.0 / 42.0,
                 kC56 = 1.0 / 56.0, kC72 = 1.0 / 72.0, kC90 = 1.0 / 90.0;

// sinc by its Taylor polynomial to x^6: exact to 1e-4 relative for |x| < 1.4 (|kappa| h < 2.8, far
// beyond the sampled ranges except on the sharpest spirals' last metres).
inline double sinc(double x) {
  const double x2 = x * x;
  return 1.0 - x2 * kC6 * (1.0 - x2 * kC20 * (1.0 - x2 * kC42));
}

// A clothoid: heading(s) = kappa0 s + rate s^2 / 2, positions at the arc lengths s[0..steps).
// Integrate (cos, sin) over kNodes uniform segments, the heading at the segment midpoints advanced
// by complex multiplication (no trigonometry per node), each segment's integral taken exactly for
// the curvature at its midpoint (the midpoint value times sinc(kappa h / 2)); the last, partial
// segment turned by the heading change to its own midpoint. 24 nodes this way beat 32 plain
// midpoint nodes (ST-P3's ranges vs a 20000-node reference: mean error 3.2 vs 6.6 mm, worst 0.09 vs
// 0.39 m on the sharpest spirals). clothoidPoints4 does the same on four clothoids with the same
// operations in the same order.
void clothoidPoints(double kappa0, double rate, const double* s, int steps, float* ox, float* oy) {
  const double h = s[steps - 1] / kNodes;
  if (!(h > 0)) {
    for (int k = 0; k < steps; ++k) ox[k] = oy[k] = 0.f;
    return;
  }
  std::array<double, kNodes + 1> nx, ny;  // every entry written below (no zero fill)
  std::array<double, kNodes> dre, dim;     // direction of segment m (heading at its midpoint)
  nx[0] = ny[0] = 0.0;
  const double theta0 = kappa0 * 0.5 * h + 0.5 * rate * 0.25 * h * h;  // heading at the first midpoint
  const double c0 = kappa0 * h + rate * h * h;                        // first increment
  const double c1 = rate * h * h;                                     // increment growth
  double er, ei, rr, ri, dr, di;
  fastSinCos(theta0, ei, er);
  fastSinCos(c0, ri, rr);
  fastSinCos(c1, di, dr);
  const double x_mid = 0.5 * h * (kappa0 + 0.5 * rate * h), x_step = 0.5 * rate * h * h;  // kappa h / 2 at midpoints
  for (int m = 0; m < kNodes; ++m) {
    dre[m] = er;
    dim[m] = ei;
    const double len = h * sinc(x_mid + m * x_step);
    nx[m + 1] = nx[m] + len * er;
    ny[m + 1] = ny[m] + len * ei;
    const double er2 = er * rr - ei * ri, ei2 = er * ri + ei * rr;
    const double rr2 = rr * dr - ri * di, ri2 = rr * di + ri * dr;
    er = er2;
    ei = ei2;
    rr = rr2;
    ri = ri2;
  }
  for (int k = 0; k < steps; ++k) {
    const double f = std::min(std::max(s[k] / h, 0.0), double(kNodes));
    const int m = std::min(static_cast<int>(f), kNodes - 1);
    const double md = m, w = f - md;
    // The partial segment's midpoint heading differs from segment m's by delta = (w - 1) h / 2
    // times the mean curvature between the two midpoints.
    const double kappa_between = kappa0 + rate * (md * h + 0.25 * (w + 1.0) * h);
    const double delta = (w - 1.0) * 0.5 * h * kappa_between;
    double sd, cd;
    if (std::abs(delta) < 1.0) {  // Taylor to the 9th / 10th power: error below 3e-8
      const double d2 = delta * delta;
      sd = delta * (1.0 - d2 * kC6 * (1.0 - d2 * kC20 * (1.0 - d2 * kC42 * (1.0 - d2 * kC72))));
      cd = 1.0 - 0.5 * d2 * (1.0 - d2 * kC12 * (1.0 - d2 * kC30 * (1.0 - d2 * kC56 * (1.0 - d2 * kC90))));
    } else {
      fastSinCos(delta, sd, cd);
    }
    const double len = sinc(0.5 * w * h * (kappa0 + rate * (md * h + 0.5 * w * h)));
    const double d_re = len * (dre[m] * cd - dim[m] * sd), d_im = len * (dim[m] * cd + dre[m] * sd);
    ox[k] = static_cast<float>(nx[m] + w * h * d_re);
    oy[k] = static_cast<float>(ny[m] + w * h * d_im);
  }
}

#ifdef OCCLOOP_HAVE_AVX2_PATH
__attribute__((target("avx2"))) inline __m256d set(double v) { return _mm256_set1_pd(v); }
__attribute__((target("avx2"))) inline __m256d add(__m256d a, __m256d b) { return _mm256_add_pd(a, b); }
__attribute__((target("avx2"))) inline __m256d sub(__m256d a, __m256d b) { return _mm256_sub_pd(a, b); }
__attribute__((target("avx2"))) inline __m256d mul(__m256d a, __m256d b) { return _mm256_mul_pd(a, b); }
__attribute__((target("avx2"))) inline __m256d gather(const double* base, __m128i idx) {
  return _mm256_mask_i32gather_pd(_mm256_setzero_pd(), base, idx, _mm256_castsi256_pd(_mm256_set1_epi64x(-1)), 8);
}
// 1 - a * (...), the nested form of the Taylor polynomials, innermost first.
__attribute__((target("avx2"))) inline __m256d oneMinus(__m256d a, __m256d inner) { return sub(set(1.0), mul(a, inner)); }
__attribute__((target("avx2"))) inline __m256d sincPoly(__m256d x) {
  const __m256d x2 = mul(x, x);
  return oneMinus(mul(x2, set(kC6)), oneMinus(mul(x2, set(kC20)), sub(set(1.0), mul(x2, set(kC42)))));
}

// clothoidPoints on four clothoids at once: lane l has kappa0[l], rate[l] and arc lengths
// s[k * 4 + l]; writes ox[l][k], oy[l][k].
__attribute__((target("avx2"))) void clothoidPoints4(const double* kappa0_in, const double* rate_in, const double* s,
                                                     int steps, float* const* ox, float* const* oy) {
  const __m256d kappa0 = _mm256_loadu_pd(kappa0_in), rate = _mm256_loadu_pd(rate_in);
  const __m256d one = set(1.0), half = set(0.5), quarter = set(0.25), zero = _mm256_setzero_pd();
  const __m256d h = _mm256_div_pd(_mm256_loadu_pd(s + (steps - 1) * 4), set(kNodes));
  const __m256d valid = _mm256_cmp_pd(h, zero, _CMP_GT_OQ);
  const __m256d hs = _mm256_blendv_pd(one, h, valid);  // keeps invalid lanes finite; zeroed at the end
  alignas(32) double nx[(kNodes + 1) * 4], ny[(kNodes + 1) * 4], dre[kNodes * 4], dim[kNodes * 4];
  _mm256_store_pd(nx, zero);
  _mm256_store_pd(ny, zero);
  const __m256d theta0 = add(mul(mul(kappa0, half), hs), mul(mul(mul(mul(half, rate), quarter), hs), hs));
  const __m256d c0 = add(mul(kappa0, hs), mul(mul(rate, hs), hs));
  const __m256d c1 = mul(mul(rate, hs), hs);
  __m256d er, ei, rr, ri, dr, di;
  fastSinCos4(theta0, ei, er);
  fastSinCos4(c0, ri, rr);
  fastSinCos4(c1, di, dr);
  const __m256d x_mid = mul(mul(half, hs), add(kappa0, mul(mul(half, rate), hs)));
  const __m256d x_step = mul(mul(mul(half, rate), hs), hs);
  for (int m = 0; m < kNodes; ++m) {
    _mm256_store_pd(dre + 4 * m, er);
    _mm256_store_pd(dim + 4 * m, ei);
    const __m256d len = mul(hs, sincPoly(add(x_mid, mul(set(m), x_step))));
    _mm256_store_pd(nx + 4 * (m + 1), add(_mm256_load_pd(nx + 4 * m), mul(len, er)));
    _mm256_store_pd(ny + 4 * (m + 1), add(_mm256_load_pd(ny + 4 * m), mul(len, ei)));
    const __m256d er2 = sub(mul(er, rr), mul(ei, ri)), ei2 = add(mul(er, ri), mul(ei, rr));
    const __m256d rr2 = sub(mul(rr, dr), mul(ri, di)), ri2 = add(mul(rr, di), mul(ri, dr));
    er = er2;
    ei = ei2;
    rr = rr2;
    ri = ri2;
  }
  const __m128i lane = _mm_setr_epi32(0, 1, 2, 3);
  const __m256d sign = set(-0.0);
  for (int k = 0; k < steps; ++k) {
    const __m256d f = _mm256_min_pd(_mm256_max_pd(_mm256_div_pd(_mm256_loadu_pd(s + 4 * k), hs), zero), set(kNodes));
    const __m256d md = _mm256_min_pd(_mm256_floor_pd(f), set(kNodes - 1));
    const __m256d w = sub(f, md);
    const __m128i idx = _mm_add_epi32(_mm_slli_epi32(_mm256_cvtpd_epi32(md), 2), lane);  // m * 4 + lane
    const __m256d kappa_between = add(kappa0, mul(rate, add(mul(md, hs), mul(mul(quarter, add(w, one)), hs))));
    const __m256d delta = mul(mul(mul(sub(w, one), half), hs), kappa_between);
    const __m256d d2 = mul(delta, delta);
    const __m256d sd_poly = mul(
        delta, oneMinus(mul(d2, set(kC6)),
                        oneMinus(mul(d2, set(kC20)), oneMinus(mul(d2, set(kC42)), sub(one, mul(d2, set(kC72)))))));
    const __m256d cd_poly = oneMinus(
        mul(half, d2), oneMinus(mul(d2, set(kC12)),
                                oneMinus(mul(d2, set(kC30)), oneMinus(mul(d2, set(kC56)), sub(one, mul(d2, set(kC90)))))));
    __m256d sd_trig, cd_trig;
    fastSinCos4(delta, sd_trig, cd_trig);
    const __m256d small = _mm256_cmp_pd(_mm256_andnot_pd(sign, delta), one, _CMP_LT_OQ);
    const __m256d sd = _mm256_blendv_pd(sd_trig, sd_poly, small), cd = _mm256_blendv_pd(cd_trig, cd_poly, small);
    const __m256d len = sincPoly(mul(mul(mul(half, w), hs), add(kappa0, mul(rate, add(mul(md, hs), mul(mul(half, w), hs))))));
    const __m256d g_re = gather(dre, idx), g_im = gather(dim, idx);
    const __m256d d_re = mul(len, sub(mul(g_re, cd), mul(g_im, sd))), d_im = mul(len, add(mul(g_im, cd), mul(g_re, sd)));
    const __m256d px = add(gather(nx, idx), mul(mul(w, hs), d_re));
    const __m256d py = add(gather(ny, idx), mul(mul(w, hs), d_im));
    alignas(32) double xs[4], ys[4];
    _mm256_store_pd(xs, _mm256_and_pd(px, valid));
    _mm256_store_pd(ys, _mm256_and_pd(py, valid));
    for (int l = 0; l < 4; ++l) {
      ox[l][k] = static_cast<float>(xs[l]);
      oy[l][k] = static_cast<float>(ys[l]);
    }
  }
}
#endif

constexpr int kRampSubSteps = 20;  // sub-steps per output step of a ramped profile

// How long a profile's acceleration ramps from a0 to accel at its jerk (s).
double rampSeconds(const CurveProfile& p) { return std::abs(p.accel - p.a0) / p.jerk; }

// The acceleration at `time` of a ramp lasting ramp_s, with a / 3 and a / 6 (the sub-step's terms).
struct RampTerms {
  double a, third, sixth;
};
RampTerms rampTermsAt(const CurveProfile& p, double ramp_s, double time) {
  const double a = time >= ramp_s ? p.accel : p.a0 + (p.accel - p.a0) * time / ramp_s;
  return {a, a / 3.0, a / 6.0};
}

}  // namespace

// Arc length and speed at t = dt .. steps * dt of a profile whose acceleration ramps from a0 to
// accel at the profile's jerk: integrated exactly per sub-step (the acceleration is piecewise
// linear in time; the sub-step holding the ramp's end is approximated), stopping rather than
// reversing. A sub-step's start takes the terms its predecessor computed for the same time, and
// past the ramp the constant acceleration's, so divisions are left only within the ramp.
void rampedSpeedProfile(const CurveProfile& p, int steps, double dt, double* s_out, float* v_out) {
  const double h = dt / kRampSubSteps;
  const double ramp_s = rampSeconds(p);
  const RampTerms settled = rampTermsAt(p, ramp_s, ramp_s);
  const auto termsAt = [&](double time) { return time >= ramp_s ? settled : rampTermsAt(p, ramp_s, time); };
  double t = 0.0, v = std::max(0.0, p.v0), s = 0.0;
  RampTerms start = termsAt(t);
  for (int k = 0; k < steps; ++k) {
    for (int m = 0; m < kRampSubSteps; ++m) {
      const double t_end = t + h;
      const RampTerms end = termsAt(t_end);
      const double v1 = v + 0.5 * (start.a + end.a) * h;
      if (v1 <= 0.0) {  // stops within the sub-step: the distance to the stop, then it stands
        const double a = 0.5 * (start.a + end.a);
        s += a < 0 ? v * v / (-2.0 * a) : 0.0;
        v = 0.0;
      } else {
        s += h * (v + h * (start.third + end.sixth));  // exact for a linear acceleration over the sub-step
        v = v1;
      }
      start = end;
      t = t_end;
    }
    s_out[k] = s;
    v_out[k] = static_cast<float>(v);
  }
}

namespace {

#ifdef OCCLOOP_HAVE_AVX2_PATH
// rampedSpeedProfile of four profiles at once, lane l writing s_out[l] and v_out[l]: the same
// operations in the same order per lane (no fused multiply-add), so the same numbers. The lanes'
// set-up is rampedSpeedProfile's, in scalar code.
__attribute__((target("avx2"))) void rampedSpeedProfiles4(const CurveProfile* const* p, int steps, double dt,
                                                          double* const* s_out, float* const* v_out) {
  const double h = dt / kRampSubSteps;
  alignas(32) double a0[4], delta[4], ramp[4], accel[4], third[4], sixth[4], v_start[4], a_start[4], third_start[4];
  for (int l = 0; l < 4; ++l) {
    a0[l] = p[l]->a0, accel[l] = p[l]->accel, delta[l] = p[l]->accel - p[l]->a0;
    ramp[l] = rampSeconds(*p[l]);
    const RampTerms settled = rampTermsAt(*p[l], ramp[l], ramp[l]), start = rampTermsAt(*p[l], ramp[l], 0.0);
    third[l] = settled.third, sixth[l] = settled.sixth;
    a_start[l] = start.a, third_start[l] = start.third;
    v_start[l] = std::max(0.0, p[l]->v0);
  }
  const __m256d va0 = _mm256_load_pd(a0), vdelta = _mm256_load_pd(delta), vramp = _mm256_load_pd(ramp);
  const __m256d vaccel = _mm256_load_pd(accel), vthird = _mm256_load_pd(third), vsixth = _mm256_load_pd(sixth);
  const __m256d zero = _mm256_setzero_pd(), vh = _mm256_set1_pd(h), half = _mm256_set1_pd(0.5);
  const __m256d three = _mm256_set1_pd(3.0), six = _mm256_set1_pd(6.0), minus_two = _mm256_set1_pd(-2.0);
  __m256d v = _mm256_load_pd(v_start), s = zero, start_a = _mm256_load_pd(a_start), start_third = _mm256_load_pd(third_start);
  double t = 0.0;
  for (int k = 0; k < steps; ++k) {
    for (int m = 0; m < kRampSubSteps; ++m) {
      const double t_end = t + h;
      const __m256d time = _mm256_set1_pd(t_end);
      const __m256d settled = _mm256_cmp_pd(time, vramp, _CMP_GE_OQ);
      __m256d end_a = vaccel, end_third = vthird, end_sixth = vsixth;
      if (_mm256_movemask_pd(settled) != 0xF) {  // a lane still ramps: its terms need the divisions
        const __m256d ramping = _mm256_add_pd(va0, _mm256_div_pd(_mm256_mul_pd(vdelta, time), vramp));
        end_a = _mm256_blendv_pd(ramping, vaccel, settled);
        end_third = _mm256_blendv_pd(_mm256_div_pd(ramping, three), vthird, settled);
        end_sixth = _mm256_blendv_pd(_mm256_div_pd(ramping, six), vsixth, settled);
      }
      const __m256d mean_a = _mm256_mul_pd(half, _mm256_add_pd(start_a, end_a));
      const __m256d v1 = _mm256_add_pd(v, _mm256_mul_pd(mean_a, vh));
      const __m256d stops = _mm256_cmp_pd(v1, zero, _CMP_LE_OQ);
      const __m256d moving =
          _mm256_mul_pd(vh, _mm256_add_pd(v, _mm256_mul_pd(vh, _mm256_add_pd(start_third, end_sixth))));
      __m256d step = moving;
      if (_mm256_movemask_pd(stops) != 0) {  // a lane stops within the sub-step
        const __m256d braking = _mm256_cmp_pd(mean_a, zero, _CMP_LT_OQ);
        const __m256d to_stop = _mm256_and_pd(_mm256_div_pd(_mm256_mul_pd(v, v), _mm256_mul_pd(minus_two, mean_a)), braking);
        step = _mm256_blendv_pd(moving, to_stop, stops);
      }
      s = _mm256_add_pd(s, step);
      v = _mm256_blendv_pd(v1, zero, stops);
      start_a = end_a, start_third = end_third;
      t = t_end;
    }
    alignas(32) double ss[4], vv[4];
    _mm256_store_pd(ss, s);
    _mm256_store_pd(vv, v);
    for (int l = 0; l < 4; ++l) s_out[l][k] = ss[l], v_out[l][k] = static_cast<float>(vv[l]);
  }
}
#endif

// Arc length (arc, steps per profile) and speed (v, from `first`) of every profile: ramped ones
// four at a time with AVX2 where allowed, the rest one at a time; constant accelerations in
// closed form. The vehicle stops rather than reverses.
void speedProfiles(const std::vector<CurveProfile>& profiles, int steps, double dt, bool vectorised, double* arc,
                   float* v) {
  std::vector<std::size_t> ramped;
  for (std::size_t c = 0; c < profiles.size(); ++c) {
    const CurveProfile& p = profiles[c];
    if (p.jerk > 0) {
      ramped.push_back(c);
      continue;
    }
    const double v_start = std::max(0.0, p.v0);
    const double t_stop = p.accel < 0 ? v_start / -p.accel : std::numeric_limits<double>::infinity();
    for (int k = 0; k < steps; ++k) {
      const double t = std::min((k + 1) * dt, t_stop);
      arc[c * steps + k] = v_start * t + 0.5 * p.accel * t * t;
      v[c * steps + k] = static_cast<float>(std::max(0.0, v_start + p.accel * (k + 1) * dt));
    }
  }
  std::size_t done = 0;
#ifdef OCCLOOP_HAVE_AVX2_PATH
  if (vectorised && __builtin_cpu_supports("avx2")) {
    // Lanes of similar ramps side by side, so that a group stops dividing when its ramps end (each
    // lane's numbers are its own, whatever its neighbours).
    std::stable_sort(ramped.begin(), ramped.end(),
                     [&](std::size_t a, std::size_t b) { return rampSeconds(profiles[a]) < rampSeconds(profiles[b]); });
    for (; done + 4 <= ramped.size(); done += 4) {
      const CurveProfile* lanes[4];
      double* s_out[4];
      float* v_out[4];
      for (int l = 0; l < 4; ++l) {
        const std::size_t c = ramped[done + l];
        lanes[l] = &profiles[c], s_out[l] = arc + c * steps, v_out[l] = v + c * steps;
      }
      rampedSpeedProfiles4(lanes, steps, dt, s_out, v_out);
    }
  }
#else
  (void)vectorised;
#endif
  for (; done < ramped.size(); ++done) {
    const std::size_t c = ramped[done];
    rampedSpeedProfile(profiles[c], steps, dt, arc + c * steps, v + c * steps);
  }
}

}  // namespace

void appendCurvatureProfileCandidates(const std::vector<CurveProfile>& profiles, int steps, double dt, CandidateSet& out,
                                      bool vectorised) {
  if (steps > 64) throw std::invalid_argument("at most 64 steps");
  const std::size_t first = out.x.size(), n = profiles.size();
  const std::size_t total = first + n * steps;
  out.x.resize(total);
  out.y.resize(total);
  out.yaw.resize(total);
  out.v.resize(total);
  std::vector<double> arc(n * steps);
  speedProfiles(profiles, steps, dt, vectorised, arc.data(), out.v.data() + first);
  std::vector<std::size_t> clothoids;
  for (std::size_t c = 0; c < n; ++c) {
    const CurveProfile& p = profiles[c];
    const double v_start = std::max(0.0, p.v0);
    const std::size_t o = first + c * steps;
    const double* s = arc.data() + c * steps;
    for (int k = 0; k < steps; ++k) out.yaw[o + k] = static_cast<float>(p.kappa0 * s[k] + 0.5 * p.rate * s[k] * s[k]);
    out.initial_speed.push_back(static_cast<float>(v_start));
    if (p.rate != 0.0) {
      clothoids.push_back(c);
      continue;
    }
    for (int k = 0; k < steps; ++k) {  // a line or a circle: closed form
      double px, py;
      circlePoint(p.kappa0, s[k], px, py);
      out.x[o + k] = static_cast<float>(px);
      out.y[o + k] = static_cast<float>(py);
    }
  }
  std::size_t done = 0;
#ifdef OCCLOOP_HAVE_AVX2_PATH
  if (vectorised && __builtin_cpu_supports("avx2")) {
    std::vector<double> lane_s(4 * static_cast<std::size_t>(steps));
    for (; done + 4 <= clothoids.size(); done += 4) {
      double k0[4], rate[4];
      float *ox[4], *oy[4];
      for (int l = 0; l < 4; ++l) {
        const std::size_t c = clothoids[done + l];
        k0[l] = profiles[c].kappa0;
        rate[l] = profiles[c].rate;
        for (int k = 0; k < steps; ++k) lane_s[4 * k + l] = arc[c * steps + k];
        ox[l] = out.x.data() + first + c * steps;
        oy[l] = out.y.data() + first + c * steps;
      }
      clothoidPoints4(k0, rate, lane_s.data(), steps, ox, oy);
    }
  }
#else
  (void)vectorised;
#endif
  for (; done < clothoids.size(); ++done) {
    const std::size_t c = clothoids[done];
    clothoidPoints(profiles[c].kappa0, profiles[c].rate, arc.data() + c * steps, steps, out.x.data() + first + c * steps,
                   out.y.data() + first + c * steps);
  }
}

void appendCurvatureProfileCandidate(double v0, double accel, double kappa0, double rate, int steps, double dt,
                                     CandidateSet& out) {
  appendCurvatureProfileCandidates({{v0, accel, kappa0, rate}}, steps, dt, out);
}

namespace {

// The route candidates of Stp3SamplerParams (route_fraction), appended to `out`; their draws come
// after every other candidate's, so those stay ST-P3's.
void appendRouteCandidates(const PlanningInput& input, const Stp3SamplerParams& p, bool ramps, Random& rng,
                           CandidateSet& out) {
  const auto& line = input.route_centreline;
  const int n = static_cast<int>(std::lround(p.num_samples * p.route_fraction));
  if (n == 0 || line.size() < 2) return;
  const std::vector<double> arcs = arcLengths(line);
  if (arcs.back() <= 0) return;
  const PolylinePoint here = projectOntoPolyline(line, Eigen::Vector2d::Zero());
  std::vector<double> dist(p.steps);
  std::vector<float> speed(p.steps);
  for (int i = 0; i < n; ++i) {
    const double accel = rng.uniform(p.acceleration[0], p.acceleration[1]);
    const double target = rng.uniform(-p.route_lateral_offset_m, p.route_lateral_offset_m);
    const double blend = rng.uniform(p.route_blend_m[0], p.route_blend_m[1]);
    CurveProfile profile{input.ego.speed, accel, 0.0, 0.0, accel, 1.0};  // the acceleration from t = 0
    if (ramps) profile.a0 = input.ego.acceleration, profile.jerk = p.acceleration_jerk;
    rampedSpeedProfile(profile, p.steps, p.dt, dist.data(), speed.data());
    for (int k = 0; k < p.steps; ++k) {
      const double u = std::min(1.0, dist[k] / blend);
      const double d = here.lateral + (target - here.lateral) * u * u * (3.0 - 2.0 * u);
      const double slope = u < 1.0 ? (target - here.lateral) * 6.0 * u * (1.0 - u) / blend : 0.0;  // dd/ds
      const PolylinePoint at = pointAtArcLength(line, arcs, here.s + dist[k]);
      out.x.push_back(static_cast<float>(at.xy.x() - d * std::sin(at.heading)));
      out.y.push_back(static_cast<float>(at.xy.y() + d * std::cos(at.heading)));
      out.yaw.push_back(static_cast<float>(at.heading + std::atan(slope)));
      out.v.push_back(speed[k]);
    }
    out.initial_speed.push_back(static_cast<float>(input.ego.speed));
  }
}

class Stp3Sampler : public TrajectorySampler {
 public:
  explicit Stp3Sampler(Stp3SamplerParams p) : p_(std::move(p)) {
    if (p_.num_samples < 3) throw std::invalid_argument("stp3 sampler: num_samples must be at least 3");
    if (p_.clothoid_scale[0] <= 0 || p_.clothoid_scale[1] < p_.clothoid_scale[0]) {
      throw std::invalid_argument("stp3 sampler: clothoid_scale must be 0 < min <= max");
    }
    const auto route = static_cast<std::size_t>(std::lround(p_.num_samples * p_.route_fraction));
    if (static_cast<std::size_t>(p_.num_samples) + route > kMaxCandidates) {
      throw std::invalid_argument(fmt::format("stp3 sampler: num_samples {} and route_fraction {:g} give {} candidates, more "
                                              "than the {} a plan may have",
                                              p_.num_samples, p_.route_fraction, p_.num_samples + route, kMaxCandidates));
    }
  }
  std::string name() const override { return "stp3"; }
  Horizon horizon() const override { return {p_.steps, p_.dt}; }

  CandidateSet sample(const PlanningInput& input) const override {
    Random rng(p_.seed);
    auto unit = [&](Random& r) { return r.uniform(); };
    auto uniform = [&](const std::array<double, 2>& r) { return rng.uniform(r[0], r[1]); };
    const double kappa0 = initialCurvature(input.ego, p_.steering_to_curvature);
    CandidateSet out;
    out.steps = p_.steps;
    out.dt = p_.dt;
    const std::size_t reserve = static_cast<std::size_t>(p_.num_samples) * p_.steps;
    out.x.reserve(reserve);
    out.y.reserve(reserve);
    out.yaw.reserve(reserve);
    out.v.reserve(reserve);
    const int n_straight = static_cast<int>(std::lround(p_.num_samples * p_.straight_fraction));
    std::vector<CurveProfile> profiles;
    profiles.reserve(p_.num_samples);
    // Which candidates ramp their acceleration: every round(1 / fraction)-th, by index, so that
    // the random draws (and so every other candidate) stay those of ST-P3's sampler.
    const bool ramps = p_.ramped_fraction > 0 && input.ego.speed >= p_.ramp_min_speed;
    const auto ramped = [&](int i) {
      return ramps && std::floor((i + 1) * p_.ramped_fraction) > std::floor(i * p_.ramped_fraction);
    };
    for (int i = 0; i < p_.num_samples; ++i) {
      const double v0 = unit(rng) < p_.current_speed_fraction ? input.ego.speed : uniform(p_.speed);
      const double accel = uniform(p_.acceleration);
      double k0 = 0.0, rate = 0.0;
      if (i >= n_straight) {
        const bool circle = unit(rng) < p_.circle_fraction;
        const double sign = unit(rng) < p_.mirror_fraction ? -1.0 : 1.0;
        if (circle) {
          k0 = sign * p_.steering_to_curvature * p_.max_steering * unit(rng);
        } else {
          const double a = uniform(p_.clothoid_scale);
          k0 = kappa0;
          rate = sign / (a * a);
        }
      }
      profiles.push_back({v0, accel, k0, rate});
      if (ramped(i)) profiles.back().a0 = input.ego.acceleration, profiles.back().jerk = p_.acceleration_jerk;
    }
    appendCurvatureProfileCandidates(profiles, p_.steps, p_.dt, out);
    appendRouteCandidates(input, p_, ramps, rng, out);
    return out;
  }

 private:
  Stp3SamplerParams p_;
};

class LatticeSampler : public TrajectorySampler {
 public:
  explicit LatticeSampler(LatticeSamplerParams p) : p_(std::move(p)) {
    if (p_.speeds.empty() || p_.accelerations.empty() || p_.curvatures.empty() || p_.curvature_rates.empty()) {
      throw std::invalid_argument("lattice sampler: speeds, accelerations, curvatures and curvature_rates must be non-empty");
    }
    checkCandidateCount("lattice", {{p_.include_current_speed ? "speeds (+ the current)" : "speeds",
                                     p_.speeds.size() + (p_.include_current_speed ? 1 : 0)},
                                    {"accelerations", p_.accelerations.size()},
                                    {"curvatures", p_.curvatures.size()},
                                    {"curvature_rates", p_.curvature_rates.size()}});
  }
  std::string name() const override { return "lattice"; }
  Horizon horizon() const override { return {p_.steps, p_.dt}; }

  CandidateSet sample(const PlanningInput& input) const override {
    std::vector<double> speeds = p_.speeds;
    if (p_.include_current_speed) speeds.push_back(std::max(0.0, input.ego.speed));
    CandidateSet out;
    out.steps = p_.steps;
    out.dt = p_.dt;
    std::vector<CurveProfile> profiles;
    for (double v : speeds) {
      for (double a : p_.accelerations) {
        for (double k : p_.curvatures) {
          for (double r : p_.curvature_rates) profiles.push_back({v, a, k, r});
        }
      }
    }
    appendCurvatureProfileCandidates(profiles, p_.steps, p_.dt, out);
    return out;
  }

 private:
  LatticeSamplerParams p_;
};

}  // namespace

void checkCandidateCount(const std::string& sampler,
                         const std::vector<std::pair<std::string, std::size_t>>& axes) {
  std::size_t product = 1;
  bool over = false;
  std::vector<std::string> parts;
  for (const auto& axis : axes) {
    if (axis.second == 0) return;  // an empty axis: no candidates at all (each sampler says so itself)
  }
  for (const auto& [key, size] : axes) {
    parts.push_back(fmt::format("{} {}", key, size));
    if (size != 0 && product > kMaxCandidates / size) over = true;
    product = over ? kMaxCandidates + 1 : product * size;
  }
  if (product <= kMaxCandidates) return;
  const std::string total = over ? fmt::format("more than {}", kMaxCandidates) : std::to_string(product);
  throw std::invalid_argument(
      fmt::format("{} sampler: {} = {} candidates per plan; at most {} (fewer values in those keys)", sampler,
                  fmt::join(parts, " x "), total, kMaxCandidates));
}

Registry<SamplerFactory>& samplerRegistry() {
  static Registry<SamplerFactory> registry("sampler");
  return registry;
}

void registerBuiltinSamplers() {
  auto& r = samplerRegistry();
  r.add("stp3", [](const SamplerSpec& s) { return makeStp3Sampler(s.stp3); });
  r.add("lattice", [](const SamplerSpec& s) { return makeLatticeSampler(s.lattice); });
  r.add("ompl_curves", [](const SamplerSpec& s) { return makeOmplCurvesSampler(s.ompl_curves); });
}

std::vector<std::string> samplerNames() {
  registerBuiltinSamplers();
  return samplerRegistry().names();
}

std::unique_ptr<TrajectorySampler> makeSampler(const SamplerSpec& spec) {
  registerBuiltinSamplers();
  return samplerRegistry().get(spec.name)(spec);
}

std::unique_ptr<TrajectorySampler> makeStp3Sampler(const Stp3SamplerParams& params) {
  return std::make_unique<Stp3Sampler>(params);
}

std::unique_ptr<TrajectorySampler> makeLatticeSampler(const LatticeSamplerParams& params) {
  return std::make_unique<LatticeSampler>(params);
}

std::vector<int> candidatesByFinalOffset(const CandidateSet& c, Command command) {
  std::vector<int> out;
  for (int i = 0; i < c.size(); ++i) {
    if (commandFromFinalOffset(c.y[c.index(i, c.steps - 1)]) == command) out.push_back(i);
  }
  if (out.empty()) {
    out.resize(c.size());
    std::iota(out.begin(), out.end(), 0);
  }
  return out;
}

std::vector<int> candidatesForCommand(const CandidateSet& c, Command command) {
  const int n = c.size();
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  const int last = c.steps - 1;
  // Thirds by (final y, index): two selections, not a sort; each third is returned in index order.
  const auto before = [&](int a, int b) {
    const float ya = c.y[c.index(a, last)], yb = c.y[c.index(b, last)];
    return ya < yb || (ya == yb && a < b);
  };
  const int third = n / 3;
  auto lo = order.begin() + third, hi = order.begin() + (n - third);
  std::nth_element(order.begin(), lo, order.end(), before);
  std::nth_element(lo, hi, order.end(), before);
  std::vector<int> out;
  switch (command) {
    case Command::Right:
      out.assign(order.begin(), lo);
      break;
    case Command::Forward:
      out.assign(lo, hi);
      break;
    case Command::Left:
      out.assign(hi, order.end());
      break;
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace occloop
