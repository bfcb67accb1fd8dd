#include "core/math/fast_trig.hpp"

#include "core/math/fast_trig_avx2.hpp"

namespace occloop {
namespace {

#ifdef OCCLOOP_HAVE_AVX2_PATH
__attribute__((target("avx2"))) void sinCosAvx2(const float* x, float* s, float* c, int count) {
  for (int b = 0; b < count; b += 4) {
    __m256d sv, cv;
    fastSinCos4(_mm256_cvtps_pd(_mm_loadu_ps(x + b)), sv, cv);
    _mm_storeu_ps(s + b, _mm256_cvtpd_ps(sv));
    _mm_storeu_ps(c + b, _mm256_cvtpd_ps(cv));
  }
}
#endif

}  // namespace

void fastSinCosBatch(const float* x, float* s, float* c, int n) {
  int done = 0;
#ifdef OCCLOOP_HAVE_AVX2_PATH
  if (__builtin_cpu_supports("avx2")) {
    done = n / 4 * 4;
    sinCosAvx2(x, s, c, done);
  }
#endif
  for (int i = done; i < n; ++i) {
    double sn, cs;
    fastSinCos(x[i], sn, cs);
    s[i] = static_cast<float>(sn);
    c[i] = static_cast<float>(cs);
  }
}

}  // namespace occloop
