// One row's neighbor list as one vector pass (distance test, self test, compaction), in the widest form the CPU
// has, picked at load time (neighbor_list_row.hpp).
#include "neighbor_list_row.hpp"

#include <cstdlib>
#if defined(__x86_64__) || defined(__SSE2__)
#include <immintrin.h>
#endif
#include <string>

namespace usph::core::detail {

namespace {

// The hits of one group of 8 candidates (bit l: candidate base + l), scalar tail of the SSE2 and AVX2 forms.
inline int32_t emit_hits(uint32_t bits, const int32_t* cj, int32_t self, int32_t* out, int32_t k) {
  for (; bits; bits &= bits - 1) {
    const int32_t j = cj[__builtin_ctz(bits)];
    out[k] = j;
    k += j != self;
  }
  return k;
}

template <bool Z>
int32_t list_row_portable(double xi, double yi, double zi, double h2, const double* cx, const double* cy,
                          const double* cz, const int32_t* cj, int32_t padded, int32_t self, int32_t* out) {
  int32_t k = 0;
  for (int32_t base = 0; base < padded; base += 8) {
    uint32_t bits = 0;
#if defined(__SSE2__)
    const __m128d vx = _mm_set1_pd(xi), vy = _mm_set1_pd(yi), vz = _mm_set1_pd(zi), vh = _mm_set1_pd(h2);
    for (int l = 0; l < 8; l += 2) {
      const __m128d dx = _mm_sub_pd(vx, _mm_loadu_pd(cx + base + l));
      const __m128d dy = _mm_sub_pd(vy, _mm_loadu_pd(cy + base + l));
      __m128d d2 = _mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy));
      if constexpr (Z) {
        const __m128d dz = _mm_sub_pd(vz, _mm_loadu_pd(cz + base + l));
        d2 = _mm_add_pd(d2, _mm_mul_pd(dz, dz));
      }
      bits |= uint32_t(_mm_movemask_pd(_mm_cmplt_pd(d2, vh))) << l;
    }
#else
    for (int l = 0; l < 8; ++l) {
      const double dx = xi - cx[base + l], dy = yi - cy[base + l], dz = Z ? zi - cz[base + l] : 0.0;
      bits |= uint32_t(dx * dx + dy * dy + dz * dz < h2) << l;
    }
#endif
    k = emit_hits(bits, cj + base, self, out, k);
  }
  return k;
}

#if defined(__x86_64__) && defined(__GNUC__)
template <bool Z>
[[gnu::target("avx2")]] int32_t list_row_avx2(double xi, double yi, double zi, double h2, const double* cx,
                                              const double* cy, const double* cz, const int32_t* cj, int32_t padded,
                                              int32_t self, int32_t* out) {
  const __m256d vx = _mm256_set1_pd(xi), vy = _mm256_set1_pd(yi), vz = _mm256_set1_pd(zi), vh = _mm256_set1_pd(h2);
  int32_t k = 0;
  for (int32_t base = 0; base < padded; base += 8) {
    uint32_t bits = 0;
    for (int l = 0; l < 8; l += 4) {
      const __m256d dx = _mm256_sub_pd(vx, _mm256_loadu_pd(cx + base + l));
      const __m256d dy = _mm256_sub_pd(vy, _mm256_loadu_pd(cy + base + l));
      __m256d d2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
      if constexpr (Z) {
        const __m256d dz = _mm256_sub_pd(vz, _mm256_loadu_pd(cz + base + l));
        d2 = _mm256_add_pd(d2, _mm256_mul_pd(dz, dz));
      }
      bits |= uint32_t(_mm256_movemask_pd(_mm256_cmp_pd(d2, vh, _CMP_LT_OQ))) << l;
    }
    k = emit_hits(bits, cj + base, self, out, k);
  }
  return k;
}

// Compacts each group's hits with a register compress and one full store (the memory form of vpcompressd is
// microcoded on some AMD cores); the store's 8 lanes may pass the list's end, which out's slack holds.
template <bool Z>
[[gnu::target("avx512f,avx512vl")]] int32_t list_row_avx512(double xi, double yi, double zi, double h2,
                                                            const double* cx, const double* cy, const double* cz,
                                                            const int32_t* cj, int32_t padded, int32_t self,
                                                            int32_t* out) {
  const __m512d vx = _mm512_set1_pd(xi), vy = _mm512_set1_pd(yi), vz = _mm512_set1_pd(zi), vh = _mm512_set1_pd(h2);
  const __m256i vself = _mm256_set1_epi32(self);
  int32_t k = 0;
  for (int32_t base = 0; base < padded; base += 8) {
    const __m512d dx = _mm512_sub_pd(vx, _mm512_loadu_pd(cx + base));
    const __m512d dy = _mm512_sub_pd(vy, _mm512_loadu_pd(cy + base));
    __m512d d2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
    if constexpr (Z) {
      const __m512d dz = _mm512_sub_pd(vz, _mm512_loadu_pd(cz + base));
      d2 = _mm512_add_pd(d2, _mm512_mul_pd(dz, dz));
    }
    const __m256i j8 = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(cj + base));
    const __mmask8 m = _mm512_cmp_pd_mask(d2, vh, _CMP_LT_OQ) & _mm256_cmpneq_epi32_mask(j8, vself);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + k), _mm256_maskz_compress_epi32(m, j8));
    k += __builtin_popcount(uint32_t(m));
  }
  return k;
}
#endif

template <bool Z>
ListRowFn pick_list_row() {
#if defined(__x86_64__) && defined(__GNUC__)
  const std::string limit = simd_cap();
  __builtin_cpu_init();
  if (limit == "avx512" && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl"))
    return list_row_avx512<Z>;
  if (limit != "sse2" && __builtin_cpu_supports("avx2")) return list_row_avx2<Z>;
#endif
  return list_row_portable<Z>;
}

}  // namespace

std::string simd_cap() {
  const char* cap = std::getenv("USPH_SIMD");
  return cap && *cap ? cap : "avx512";
}

const ListRowFn list_row_3d = pick_list_row<true>();
const ListRowFn list_row_2d = pick_list_row<false>();

const char* list_row_form() {
#if defined(__x86_64__) && defined(__GNUC__)
  if (list_row_3d == list_row_avx512<true>) return "avx512";
  if (list_row_3d == list_row_avx2<true>) return "avx2";
#endif
#if defined(__SSE2__)
  return "sse2";
#else
  return "scalar";
#endif
}

}  // namespace usph::core::detail
