#pragma once
// fastSinCos on four doubles with AVX2, for kernels compiled with __attribute__((target("avx2"))):
// the same reduction, polynomials (same evaluation order, no fused multiply-add) and quadrant
// selection as the scalar function, so both give the same bits. Callers check the CPU at run time.

#include "core/math/fast_trig.hpp"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define OCCLOOP_HAVE_AVX2_PATH 1

namespace occloop {

__attribute__((target("avx2"))) inline void fastSinCos4(__m256d v, __m256d& s_out, __m256d& c_out) {
  const __m256d two_over_pi = _mm256_set1_pd(0.63661977236758134308);
  const __m256d pio2_hi = _mm256_set1_pd(1.57079632673412561417), pio2_lo = _mm256_set1_pd(6.07710050650619224932e-11);
  const __m256d round = _mm256_set1_pd(6755399441055744.0), one = _mm256_set1_pd(1.0), half = _mm256_set1_pd(0.5);
  const __m256d s1 = _mm256_set1_pd(-1.66666666666666324348e-01), s2 = _mm256_set1_pd(8.33333333332248946124e-03);
  const __m256d s3 = _mm256_set1_pd(-1.98412698298579493134e-04), s4 = _mm256_set1_pd(2.75573137070700676789e-06);
  const __m256d s5 = _mm256_set1_pd(-2.50507602534068634195e-08), s6 = _mm256_set1_pd(1.58969099521155010221e-10);
  const __m256d c1 = _mm256_set1_pd(4.16666666666666019037e-02), c2 = _mm256_set1_pd(-1.38888888888741095749e-03);
  const __m256d c3 = _mm256_set1_pd(2.48015872894767294178e-05), c4 = _mm256_set1_pd(-2.75573143513906633035e-07);
  const __m256d c5 = _mm256_set1_pd(2.08757232129817482790e-09), c6 = _mm256_set1_pd(-1.13596475577881948265e-11);
  const __m256d sign = _mm256_set1_pd(-0.0);
  const __m128i one_i = _mm_set1_epi32(1), two_i = _mm_set1_epi32(2);
  const __m256d k = _mm256_sub_pd(_mm256_add_pd(_mm256_mul_pd(v, two_over_pi), round), round);
  const __m256d r = _mm256_sub_pd(_mm256_sub_pd(v, _mm256_mul_pd(k, pio2_hi)), _mm256_mul_pd(k, pio2_lo));
  const __m256d r2 = _mm256_mul_pd(r, r);
  __m256d ps = _mm256_add_pd(s5, _mm256_mul_pd(r2, s6));
  ps = _mm256_add_pd(s4, _mm256_mul_pd(r2, ps));
  ps = _mm256_add_pd(s3, _mm256_mul_pd(r2, ps));
  ps = _mm256_add_pd(s2, _mm256_mul_pd(r2, ps));
  ps = _mm256_add_pd(s1, _mm256_mul_pd(r2, ps));
  const __m256d sr = _mm256_add_pd(r, _mm256_mul_pd(_mm256_mul_pd(r, r2), ps));
  __m256d pc = _mm256_add_pd(c5, _mm256_mul_pd(r2, c6));
  pc = _mm256_add_pd(c4, _mm256_mul_pd(r2, pc));
  pc = _mm256_add_pd(c3, _mm256_mul_pd(r2, pc));
  pc = _mm256_add_pd(c2, _mm256_mul_pd(r2, pc));
  pc = _mm256_add_pd(c1, _mm256_mul_pd(r2, pc));
  const __m256d cr = _mm256_add_pd(_mm256_sub_pd(one, _mm256_mul_pd(half, r2)), _mm256_mul_pd(_mm256_mul_pd(r2, r2), pc));
  // Quadrant q = k mod 4: q odd swaps sin and cos; sin negated for q in {2, 3}, cos for q in {1, 2}.
  const __m128i q = _mm256_cvtpd_epi32(k);
  const __m256d swap = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm_cmpeq_epi32(_mm_and_si128(q, one_i), one_i)));
  const __m256d neg_s = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm_cmpeq_epi32(_mm_and_si128(q, two_i), two_i)));
  const __m128i q1 = _mm_add_epi32(q, one_i);
  const __m256d neg_c = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm_cmpeq_epi32(_mm_and_si128(q1, two_i), two_i)));
  s_out = _mm256_xor_pd(_mm256_blendv_pd(sr, cr, swap), _mm256_and_pd(neg_s, sign));
  c_out = _mm256_xor_pd(_mm256_blendv_pd(cr, sr, swap), _mm256_and_pd(neg_c, sign));
}

}  // namespace occloop
#endif
