// The cell keys of NeighborGrid's sort for grids without a periodic axis, in three forms picked at load time
// (cell_keys.hpp): AVX-512, SSE4.1 and baseline x86-64.
#include "cell_keys.hpp"

#include "neighbor_list_row.hpp"

#include <cmath>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace usph::core::detail {

namespace {

// The cell keys of particles [begin, end) when no axis is periodic: the same operations as the general loop in
// compute_keys, without its per-axis periodic branches. Compiled a second time for SSE4.1, where floor() is one
// round instruction (baseline x86-64 has none), and picked at load time like the list forms (not target_clones: an
// ifunc resolver in the statically linked core runs before ThreadSanitizer's runtime and crashes it). GCC 12 does
// not vectorize it: int64_t(floor(v)) becomes lfloor.
template <int D>
[[gnu::always_inline]] inline void open_keys_d(const double* const x[3], const double* origin, const double* cell,
                                                const int64_t* top, int32_t begin, int32_t end, uint64_t* keys) {
  for (int32_t i = begin; i < end; ++i) {
    uint64_t key = 0;
    for (int a = 0; a < D; ++a) {
      const int64_t k = int64_t(std::floor((x[a][i] - origin[a]) / cell[a]));
      const uint64_t c = uint64_t(k < 0 ? 0 : k > top[a] ? top[a] : k);
      key |= (D == 3 ? spread3(c) : spread2(c)) << a;
    }
    keys[i] = key;
  }
}
#if defined(__x86_64__) && defined(__GNUC__)
// GCC 12 warns inside its own AVX-512 headers (_mm512_undefined_pd, its bug 105593); the code here is not at fault.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// The same keys eight lanes at a time (GCC 12 does not vectorize the loop above): floor, a clamp to [0, top] done
// in double (NaN clamps to 0, as the int64 form's "indefinite" value does), the conversion and the Morton spread.
[[gnu::target("avx512f,avx512dq"), gnu::always_inline]] inline __m512i lane_cells(__m512d v, double o, double c,
                                                                                double t) {
  __m512d k = _mm512_roundscale_pd(_mm512_div_pd(_mm512_sub_pd(v, _mm512_set1_pd(o)), _mm512_set1_pd(c)),
                                   _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
  k = _mm512_max_pd(k, _mm512_setzero_pd());  // max(NaN, 0) is 0: the second operand is returned
  k = _mm512_min_pd(k, _mm512_set1_pd(t));
  return _mm512_cvttpd_epu64(k);
}
// The Morton spread of spread2 / spread3 above, per lane: after the first mask, each step is v = (v | v << s) & m.
struct SpreadStep {
  int shift;
  uint64_t mask;
};
constexpr SpreadStep spread2_steps[] = {{16, 0x0000ffff0000ffffull}, {8, 0x00ff00ff00ff00ffull},
                                        {4, 0x0f0f0f0f0f0f0f0full},  {2, 0x3333333333333333ull},
                                        {1, 0x5555555555555555ull}};
constexpr SpreadStep spread3_steps[] = {{32, 0x1f00000000ffffull}, {16, 0x1f0000ff0000ffull},
                                        {8, 0x100f00f00f00f00full}, {4, 0x10c30c30c30c30c3ull},
                                        {2, 0x1249249249249249ull}};
template <int D>
[[gnu::target("avx512f"), gnu::always_inline]] inline __m512i lane_spread(__m512i v) {
  v = _mm512_and_si512(v, _mm512_set1_epi64(D == 3 ? 0x1fffffll : 0xffffffffll));
  for (const SpreadStep& s : D == 3 ? spread3_steps : spread2_steps)
    v = _mm512_and_si512(_mm512_or_si512(v, _mm512_slli_epi64(v, unsigned(s.shift))),
                         _mm512_set1_epi64(int64_t(s.mask)));
  return v;
}
[[gnu::target("avx512f,avx512dq")]] void open_keys_avx512(const double* const x[3], int dims, const double* origin,
                                                        const double* cell, const int64_t* top, int32_t begin,
                                                        int32_t end, uint64_t* keys) {
  const bool three = dims == 3;
  const double t[3] = {double(top[0]), double(top[1]), three ? double(top[2]) : 0.0};
  int32_t i = begin;
  for (; i + 8 <= end; i += 8) {
    const __m512i a = lane_cells(_mm512_loadu_pd(x[0] + i), origin[0], cell[0], t[0]);
    const __m512i b = lane_cells(_mm512_loadu_pd(x[1] + i), origin[1], cell[1], t[1]);
    __m512i key;
    if (three) {
      const __m512i z = lane_cells(_mm512_loadu_pd(x[2] + i), origin[2], cell[2], t[2]);
      key = _mm512_or_si512(_mm512_or_si512(lane_spread<3>(a), _mm512_slli_epi64(lane_spread<3>(b), 1)),
                            _mm512_slli_epi64(lane_spread<3>(z), 2));
    } else {
      key = _mm512_or_si512(lane_spread<2>(a), _mm512_slli_epi64(lane_spread<2>(b), 1));
    }
    _mm512_storeu_si512(keys + i, key);
  }
  // The tail, as the scalar form computes it.
  if (three)
    open_keys_d<3>(x, origin, cell, top, i, end, keys);
  else
    open_keys_d<2>(x, origin, cell, top, i, end, keys);
}
#pragma GCC diagnostic pop
#endif
void open_keys_portable(const double* const x[3], int dims, const double* origin, const double* cell,
                        const int64_t* top, int32_t begin, int32_t end, uint64_t* keys) {
  if (dims == 3)
    open_keys_d<3>(x, origin, cell, top, begin, end, keys);
  else
    open_keys_d<2>(x, origin, cell, top, begin, end, keys);
}
#if defined(__x86_64__) && defined(__GNUC__)
[[gnu::target("sse4.1")]] void open_keys_sse41(const double* const x[3], int dims, const double* origin,
                                               const double* cell, const int64_t* top, int32_t begin, int32_t end,
                                               uint64_t* keys) {
  if (dims == 3)
    open_keys_d<3>(x, origin, cell, top, begin, end, keys);
  else
    open_keys_d<2>(x, origin, cell, top, begin, end, keys);
}
#endif
// USPH_SIMD caps it as it caps the list forms (simd_cap), so the tests run every form.
OpenKeysFn pick_open_keys() {
#if defined(__x86_64__) && defined(__GNUC__)
  __builtin_cpu_init();
  if (simd_cap() == "avx512" && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq"))
    return open_keys_avx512;
  if (__builtin_cpu_supports("sse4.1")) return open_keys_sse41;
#endif
  return open_keys_portable;
}

}  // namespace

const OpenKeysFn open_keys = pick_open_keys();

}  // namespace usph::core::detail
