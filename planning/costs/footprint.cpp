#include "planning/costs/footprint.hpp"

#include <algorithm>
#include <cmath>

namespace occloop {

OrientedRect footprintRect(const EgoFootprint& fp, double x, double y, double yaw, double margin, double ahead) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double along = fp.center_ahead_of_rear_axle + ahead;
  return {x + c * along, y + s * along, c, s, 0.5 * fp.length + margin, 0.5 * fp.width + margin};
}

float LayerPrefixSum::sum(const OrientedRect& r) const {
  float total = 0.f;
  const int stride = grid_.nx + 1, ch = channels_;
  forEachRectRow(grid_, r, [&](int j, int i0, int i1) {
    const float* p = prefix_.get() + static_cast<std::size_t>(j) * stride * ch;
    total += p[(i1 + 1) * ch] - p[i0 * ch];
  });
  return total;
}

void NonzeroCounts::build(const std::vector<const float*>& layers, const BevGridSpec& grid) {
  grid_ = grid;
  const std::size_t stride = grid.nx + 1;
  table_.assign(stride * (grid.ny + 1), 0);
  std::vector<std::uint8_t> any(grid.nx);
  for (int j = 0; j < grid.ny; ++j) {
    const std::size_t row = static_cast<std::size_t>(j) * grid.nx;
    std::fill(any.begin(), any.end(), 0);
    for (const float* layer : layers) {
      for (int i = 0; i < grid.nx; ++i) any[i] |= layer[row + i] != 0.f;
    }
    const std::int32_t* below = table_.data() + static_cast<std::size_t>(j) * stride;
    std::int32_t* here = table_.data() + static_cast<std::size_t>(j + 1) * stride;
    std::int32_t in_row = 0;
    for (int i = 0; i < grid.nx; ++i) {
      in_row += any[i];
      here[i + 1] = below[i + 1] + in_row;
    }
  }
}

bool NonzeroCounts::anyNear(const OrientedRect& r) const {
  using footprint_detail::fastFloor;
  const double inv = 1.0 / grid_.resolution;
  const double c = std::abs(r.cos_yaw), s = std::abs(r.sin_yaw);
  const double ext_x = c * r.half_length + s * r.half_width, ext_y = s * r.half_length + c * r.half_width;
  // Cell i's centre lies at min + (i + 0.5) res: the cells whose centres the box can hold, widened by one.
  const int i0 = std::max(0, fastFloor((r.cx - ext_x - grid_.min_x) * inv - 0.5));
  const int i1 = std::min(grid_.nx - 1, fastFloor((r.cx + ext_x - grid_.min_x) * inv - 0.5) + 1);
  const int j0 = std::max(0, fastFloor((r.cy - ext_y - grid_.min_y) * inv - 0.5));
  const int j1 = std::min(grid_.ny - 1, fastFloor((r.cy + ext_y - grid_.min_y) * inv - 0.5) + 1);
  if (i0 > i1 || j0 > j1) return false;
  const std::size_t stride = grid_.nx + 1;
  const auto at = [&](int i, int j) { return table_[static_cast<std::size_t>(j) * stride + i]; };
  return at(i1 + 1, j1 + 1) - at(i0, j1 + 1) - at(i1 + 1, j0) + at(i0, j0) > 0;
}

int LayerPrefixSum::count(const OrientedRect& r) const {
  int n = 0;
  forEachRectRow(grid_, r, [&](int, int i0, int i1) { n += i1 - i0 + 1; });
  return n;
}

}  // namespace occloop

// ---- batches of poses --------------------------------------------------------------------------
//
// Single precision, the same operations in the same order on both paths (no fused multiply-add),
// so the vectorised and the portable path pick the same cells on every CPU. A cell centre is
// classified correctly unless it lies within ~1e-6 m of the rectangle's edge: the x-interval of a
// nearly axis-parallel edge loses digits, but only along that edge, where the perpendicular
// distance, which decides, stays accurate.

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define OCCLOOP_HAVE_AVX2_PATH 1
#endif

namespace occloop {
namespace {

constexpr float kAxisEps = 1e-7f;  // |cos| or |sin| below this: that edge pair is axis-parallel

// Per-pose set-up shared by both paths, in index units of the grid.
struct BatchConstants {
  float res, inv, min_x, min_y, hl, hw, along;
  int nx, ny, stride;
  BatchConstants(const BevGridSpec& g, const RectShape& s)
      : res(static_cast<float>(g.resolution)),
        inv(static_cast<float>(1.0 / g.resolution)),
        min_x(static_cast<float>(g.min_x)),
        min_y(static_cast<float>(g.min_y)),
        hl(static_cast<float>(s.half_length)),
        hw(static_cast<float>(s.half_width)),
        along(static_cast<float>(s.along)),
        nx(g.nx),
        ny(g.ny),
        stride(g.nx + 1) {}
};

// Sums of L interleaved channels under one pose's rectangle, added to out[c][q].
template <int L>
void sumOnePose(const float* prefix, const BatchConstants& k, const PoseBatch& p, int q, float* const* out) {
  const float c = p.cos_yaw[q], s = p.sin_yaw[q];
  const float cx = p.x[q] + c * k.along, cy = p.y[q] + s * k.along;
  const float abs_c = std::abs(c), abs_s = std::abs(s);
  const float ext_y = abs_s * k.hl + abs_c * k.hw;
  const float j0 = std::max(std::ceil((cy - ext_y - k.min_y) * k.inv - 0.5f), 0.f);
  const float j1 = std::min(std::floor((cy + ext_y - k.min_y) * k.inv - 0.5f), static_cast<float>(k.ny - 1));
  const float dy0 = (k.min_y + (j0 + 0.5f) * k.res) - cy;
  const float cx_idx = (cx - k.min_x) * k.inv - 0.5f;
  const bool u_vertical = abs_c < kAxisEps, w_vertical = abs_s < kAxisEps;
  const float a_slope = u_vertical ? 0.f : -s / c * k.inv, a_half = u_vertical ? 1e30f : k.hl / abs_c * k.inv;
  const float b_slope = w_vertical ? 0.f : c / s * k.inv, b_half = w_vertical ? 1e30f : k.hw / abs_s * k.inv;
  float total[L] = {};
  for (float j = j0, step = 0.f; j <= j1; j += 1.f, step += 1.f) {
    const float dy = dy0 + step * k.res;
    if (u_vertical && std::abs(s * dy) > k.hl) continue;
    if (w_vertical && std::abs(c * dy) > k.hw) continue;
    const float ua = cx_idx + a_slope * dy, ub = cx_idx + b_slope * dy;
    const float lo = std::max(ua - a_half, ub - b_half), hi = std::min(ua + a_half, ub + b_half);
    const float i0 = std::min(std::max(std::ceil(lo), 0.f), static_cast<float>(k.nx));
    const float i1 = std::max(std::min(std::floor(hi), static_cast<float>(k.nx - 1)), -1.f);
    if (i0 > i1) continue;
    const float row = j * static_cast<float>(k.stride);
    const float* hi_entry = prefix + static_cast<int>(row + i1 + 1.f) * L;
    const float* lo_entry = prefix + static_cast<int>(row + i0) * L;
    for (int ch = 0; ch < L; ++ch) total[ch] += hi_entry[ch] - lo_entry[ch];
  }
  for (int ch = 0; ch < L; ++ch) out[ch][q] = total[ch];
}

#ifdef OCCLOOP_HAVE_AVX2_PATH
// Eight poses at a time: per grid row, the column interval of every pose, then a gather of the two
// prefix entries (one float per lane for one channel, a float pair for two). Lanes past their last
// row or with an empty interval read entry 0 twice and so add nothing.
template <int L>
__attribute__((target("avx2"))) void sumBatchAvx2(const float* prefix, const BatchConstants& k, const PoseBatch& p,
                                                  float* const* out, int count) {
  static_assert(L == 1 || L == 2, "one or two channels");
  const __m256 res = _mm256_set1_ps(k.res), inv = _mm256_set1_ps(k.inv);
  const __m256 min_x = _mm256_set1_ps(k.min_x), min_y = _mm256_set1_ps(k.min_y);
  const __m256 hl = _mm256_set1_ps(k.hl), hw = _mm256_set1_ps(k.hw), along = _mm256_set1_ps(k.along);
  const __m256 half = _mm256_set1_ps(0.5f), zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.f);
  const __m256 eps = _mm256_set1_ps(kAxisEps), huge = _mm256_set1_ps(1e30f), sign = _mm256_set1_ps(-0.f);
  const __m256 nx_f = _mm256_set1_ps(static_cast<float>(k.nx)), nx_last = _mm256_set1_ps(static_cast<float>(k.nx - 1));
  const __m256 ny_last = _mm256_set1_ps(static_cast<float>(k.ny - 1)), minus_one = _mm256_set1_ps(-1.f);
  const __m256 stride = _mm256_set1_ps(static_cast<float>(k.stride));
  for (int b = 0; b < count; b += 8) {
    const __m256 c = _mm256_loadu_ps(p.cos_yaw + b), s = _mm256_loadu_ps(p.sin_yaw + b);
    const __m256 cx = _mm256_add_ps(_mm256_loadu_ps(p.x + b), _mm256_mul_ps(c, along));
    const __m256 cy = _mm256_add_ps(_mm256_loadu_ps(p.y + b), _mm256_mul_ps(s, along));
    const __m256 abs_c = _mm256_andnot_ps(sign, c), abs_s = _mm256_andnot_ps(sign, s);
    const __m256 ext_y = _mm256_add_ps(_mm256_mul_ps(abs_s, hl), _mm256_mul_ps(abs_c, hw));
    const __m256 j0 = _mm256_max_ps(
        _mm256_ceil_ps(_mm256_sub_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_sub_ps(cy, ext_y), min_y), inv), half)), zero);
    const __m256 j1 = _mm256_min_ps(
        _mm256_floor_ps(_mm256_sub_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_add_ps(cy, ext_y), min_y), inv), half)), ny_last);
    alignas(32) float rows[8];
    _mm256_store_ps(rows, _mm256_sub_ps(j1, j0));
    const int max_rows = static_cast<int>(*std::max_element(rows, rows + 8)) + 1;
    const __m256 dy0 = _mm256_sub_ps(_mm256_add_ps(min_y, _mm256_mul_ps(_mm256_add_ps(j0, half), res)), cy);
    const __m256 cx_idx = _mm256_sub_ps(_mm256_mul_ps(_mm256_sub_ps(cx, min_x), inv), half);
    const __m256 u_vertical = _mm256_cmp_ps(abs_c, eps, _CMP_LT_OQ), w_vertical = _mm256_cmp_ps(abs_s, eps, _CMP_LT_OQ);
    const __m256 a_slope = _mm256_blendv_ps(_mm256_mul_ps(_mm256_div_ps(_mm256_xor_ps(s, sign), c), inv), zero, u_vertical);
    const __m256 a_half = _mm256_blendv_ps(_mm256_mul_ps(_mm256_div_ps(hl, abs_c), inv), huge, u_vertical);
    const __m256 b_slope = _mm256_blendv_ps(_mm256_mul_ps(_mm256_div_ps(c, s), inv), zero, w_vertical);
    const __m256 b_half = _mm256_blendv_ps(_mm256_mul_ps(_mm256_div_ps(hw, abs_s), inv), huge, w_vertical);
    // Lanes with an axis-parallel heading need the row-only constraints; most groups have none.
    const bool any_axis = _mm256_movemask_ps(_mm256_or_ps(u_vertical, w_vertical)) != 0;
    __m256 acc0 = zero, acc1 = zero, j = j0, step = zero;
    for (int r = 0; r < max_rows; ++r) {
      // The portable path's operations in its order (no fused multiply-add).
      const __m256 dy = _mm256_add_ps(dy0, _mm256_mul_ps(step, res));
      const __m256 ua = _mm256_add_ps(cx_idx, _mm256_mul_ps(a_slope, dy));
      const __m256 ub = _mm256_add_ps(cx_idx, _mm256_mul_ps(b_slope, dy));
      const __m256 lo = _mm256_max_ps(_mm256_sub_ps(ua, a_half), _mm256_sub_ps(ub, b_half));
      const __m256 hi = _mm256_min_ps(_mm256_add_ps(ua, a_half), _mm256_add_ps(ub, b_half));
      const __m256 i0 = _mm256_min_ps(_mm256_max_ps(_mm256_ceil_ps(lo), zero), nx_f);
      const __m256 i1 = _mm256_max_ps(_mm256_min_ps(_mm256_floor_ps(hi), nx_last), minus_one);
      __m256 valid = _mm256_and_ps(_mm256_cmp_ps(j, j1, _CMP_LE_OQ), _mm256_cmp_ps(i0, i1, _CMP_LE_OQ));
      if (any_axis) {
        const __m256 sdy = _mm256_andnot_ps(sign, _mm256_mul_ps(s, dy)), cdy = _mm256_andnot_ps(sign, _mm256_mul_ps(c, dy));
        valid = _mm256_andnot_ps(_mm256_and_ps(u_vertical, _mm256_cmp_ps(sdy, hl, _CMP_GT_OQ)), valid);
        valid = _mm256_andnot_ps(_mm256_and_ps(w_vertical, _mm256_cmp_ps(cdy, hw, _CMP_GT_OQ)), valid);
      }
      const __m256 row = _mm256_mul_ps(j, stride);
      if constexpr (L == 1) {
        // Masked gathers: invalid lanes load nothing and add zero.
        const __m256i lo_idx = _mm256_cvttps_epi32(_mm256_add_ps(row, i0));
        const __m256i hi_idx = _mm256_cvttps_epi32(_mm256_add_ps(_mm256_add_ps(row, i1), one));
        const __m256 v_hi = _mm256_mask_i32gather_ps(zero, prefix, hi_idx, valid, 4);
        const __m256 v_lo = _mm256_mask_i32gather_ps(zero, prefix, lo_idx, valid, 4);
        acc0 = _mm256_add_ps(acc0, _mm256_sub_ps(v_hi, v_lo));
      } else {
        const __m256i lo_idx = _mm256_cvttps_epi32(_mm256_and_ps(valid, _mm256_add_ps(row, i0)));
        const __m256i hi_idx = _mm256_cvttps_epi32(_mm256_and_ps(valid, _mm256_add_ps(_mm256_add_ps(row, i1), one)));
        // A float pair per lane, gathered as one 64-bit element: lanes 0-3, then 4-7.
        const double* pairs = reinterpret_cast<const double*>(prefix);
        const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1)), none = _mm256_setzero_pd();
        const __m256d h0 = _mm256_mask_i32gather_pd(none, pairs, _mm256_castsi256_si128(hi_idx), all, 8);
        const __m256d l0 = _mm256_mask_i32gather_pd(none, pairs, _mm256_castsi256_si128(lo_idx), all, 8);
        const __m256d h1 = _mm256_mask_i32gather_pd(none, pairs, _mm256_extracti128_si256(hi_idx, 1), all, 8);
        const __m256d l1 = _mm256_mask_i32gather_pd(none, pairs, _mm256_extracti128_si256(lo_idx, 1), all, 8);
        acc0 = _mm256_add_ps(acc0, _mm256_sub_ps(_mm256_castpd_ps(h0), _mm256_castpd_ps(l0)));
        acc1 = _mm256_add_ps(acc1, _mm256_sub_ps(_mm256_castpd_ps(h1), _mm256_castpd_ps(l1)));
      }
      j = _mm256_add_ps(j, one);
      step = _mm256_add_ps(step, one);
    }
    if constexpr (L == 1) {
      _mm256_storeu_ps(out[0] + b, acc0);
    } else {
      alignas(32) float v[16];  // (channel 0, channel 1) of lanes 0..7
      _mm256_store_ps(v, acc0);
      _mm256_store_ps(v + 8, acc1);
      for (int l = 0; l < 8; ++l) {
        out[0][b + l] = v[2 * l];
        out[1][b + l] = v[2 * l + 1];
      }
    }
  }
}

bool cpuHasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#endif

}  // namespace

namespace {

// One row's prefix sums, out[0] = 0, out[i + 1] = sum of the first i + 1 values, in blocks of eight:
// within each half of a block, x[k] += x[k - 1], then x[k] += x[k - 2]; the upper half adds the lower
// half's total; the block adds the running total. The rest of the row, sequentially.
inline void prefixRowPortable(const float* a, const float* b, float* out, int nx) {
  out[0] = 0.f;
  float carry = 0.f;
  int i = 0;
  for (; i + 8 <= nx; i += 8) {
    float x[8];
    for (int k = 0; k < 8; ++k) x[k] = b ? a[i + k] * b[i + k] : a[i + k];
    for (int half = 0; half < 8; half += 4) {
      float* h = x + half;
      const float s1[4] = {h[0], h[1] + h[0], h[2] + h[1], h[3] + h[2]};
      h[0] = s1[0];
      h[1] = s1[1];
      h[2] = s1[2] + s1[0];
      h[3] = s1[3] + s1[1];
    }
    for (int k = 4; k < 8; ++k) x[k] = x[k] + x[3];
    for (int k = 0; k < 8; ++k) out[i + k + 1] = x[k] + carry;
    carry = out[i + 8];
  }
  for (; i < nx; ++i) out[i + 1] = out[i] + (b ? a[i] * b[i] : a[i]);
}

#ifdef OCCLOOP_HAVE_AVX2_PATH
__attribute__((target("avx2"))) void prefixRowAvx2(const float* a, const float* b, float* out, int nx) {
  out[0] = 0.f;
  __m256 carry = _mm256_setzero_ps();
  int i = 0;
  for (; i + 8 <= nx; i += 8) {
    __m256 x = _mm256_loadu_ps(a + i);
    if (b) x = _mm256_mul_ps(x, _mm256_loadu_ps(b + i));
    x = _mm256_add_ps(x, _mm256_castsi256_ps(_mm256_slli_si256(_mm256_castps_si256(x), 4)));
    x = _mm256_add_ps(x, _mm256_castsi256_ps(_mm256_slli_si256(_mm256_castps_si256(x), 8)));
    const __m256 low_total = _mm256_permute_ps(x, 0xFF);  // element 3 of each half, broadcast in it
    x = _mm256_add_ps(x, _mm256_permute2f128_ps(low_total, low_total, 0x08));  // (0, low total)
    x = _mm256_add_ps(x, carry);
    _mm256_storeu_ps(out + i + 1, x);
    const __m256 last = _mm256_permute_ps(x, 0xFF);
    carry = _mm256_permute2f128_ps(last, last, 0x11);  // element 7 everywhere
  }
  for (; i < nx; ++i) out[i + 1] = out[i] + (b ? a[i] * b[i] : a[i]);
}
#endif

}  // namespace

namespace {

// One row by the vectorised or the portable path (the same bits either way).
void prefixRow(const float* a, const float* b, float* out, int nx, bool vectorised) {
#ifdef OCCLOOP_HAVE_AVX2_PATH
  if (vectorised) {
    prefixRowAvx2(a, b, out, nx);
    return;
  }
#else
  (void)vectorised;
#endif
  prefixRowPortable(a, b, out, nx);
}

bool useAvx2() {
#ifdef OCCLOOP_HAVE_AVX2_PATH
  return cpuHasAvx2();
#else
  return false;
#endif
}

}  // namespace

void LayerPrefixSum::buildRows(const float* layer, const float* factor, const BevGridSpec& grid, bool vectorised) {
  grid_ = grid;
  channels_ = 1;
  const std::size_t stride = grid.nx + 1;
  float* prefix = allocate(static_cast<std::size_t>(grid.ny) * stride);
  for (int j = 0; j < grid.ny; ++j) {
    const std::size_t row = static_cast<std::size_t>(j) * grid.nx;
    prefixRow(layer + row, factor ? factor + row : nullptr, prefix + j * stride, grid.nx, vectorised);
  }
}

void LayerPrefixSum::buildProduct(const float* layer, const float* factor, const BevGridSpec& grid) {
  buildRows(layer, factor, grid, useAvx2());
}

void LayerPrefixSum::buildPortable(const float* layer, const float* factor, const BevGridSpec& grid) {
  buildRows(layer, factor, grid, false);
}

void LayerPrefixSum::build(const float* layer0, const float* layer1, const BevGridSpec& grid) {
  // Each layer's rows as the single-layer build sums them (the same bits), then interleaved.
  grid_ = grid;
  channels_ = 2;
  const int nx = grid.nx;
  const std::size_t stride = nx + 1;
  float* prefix = allocate(2 * static_cast<std::size_t>(grid.ny) * stride);
  std::vector<float> row0(stride), row1(stride);
  const bool vectorised = useAvx2();
  for (int j = 0; j < grid.ny; ++j) {
    const std::size_t row = static_cast<std::size_t>(j) * nx;
    prefixRow(layer0 + row, nullptr, row0.data(), nx, vectorised);
    prefixRow(layer1 + row, nullptr, row1.data(), nx, vectorised);
    float* out = prefix + 2 * j * stride;
    for (std::size_t i = 0; i < stride; ++i) {
      out[2 * i] = row0[i];
      out[2 * i + 1] = row1[i];
    }
  }
}

namespace {

// The portable path over poses [first, n) of the batch.
void sumPosesPortable(const float* prefix, int channels, const BatchConstants& k, const PoseBatch& p, int first,
                      float* const* out) {
  for (int q = first; q < p.n; ++q) {
    if (channels == 1) {
      sumOnePose<1>(prefix, k, p, q, out);
    } else {
      sumOnePose<2>(prefix, k, p, q, out);
    }
  }
}

}  // namespace

void LayerPrefixSum::sumBatchScalar(const PoseBatch& p, const RectShape& shape, float* const* out) const {
  sumPosesPortable(prefix_.get(), channels_, BatchConstants(grid_, shape), p, 0, out);
}

bool LayerPrefixSum::vectorised() { return useAvx2(); }

void LayerPrefixSum::sumBatch(const PoseBatch& p, const RectShape& shape, float* const* out) const {
  const BatchConstants k(grid_, shape);
  int whole = 0;
#ifdef OCCLOOP_HAVE_AVX2_PATH
  if (cpuHasAvx2()) {
    whole = p.n / 8 * 8;
    if (channels_ == 1) {
      sumBatchAvx2<1>(prefix_.get(), k, p, out, whole);
    } else {
      sumBatchAvx2<2>(prefix_.get(), k, p, out, whole);
    }
  }
#endif
  sumPosesPortable(prefix_.get(), channels_, k, p, whole, out);  // the rest: fewer than eight poses
}

}  // namespace occloop
