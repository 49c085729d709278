#pragma once
// Particle rows (x, y, z of a Vec3 array, 3 doubles each) to SIMD columns of four and back, in
// AVX2 registers: the transposes the bond and contact kernels' gathers and copies do for four bonds
// or pairs at a time. Only for functions compiled for AVX2 (target("avx2") or a clone of it): the
// helpers are always_inline into them. They copy doubles and do no arithmetic, so a kernel that
// uses them has the scalar copy's results.
#if defined(__x86_64__)
#include <immintrin.h>

#include <cstddef>

#define DEMBREAK_AVX2 __attribute__((target("avx2"), always_inline)) inline

namespace dembreak::simd_rows {

/// The columns x, y, z of four rows at p + k0 … p + k3, each read as one 256-bit load with the
/// fourth lane masked off (nothing past a row's z is read): 4 loads and 7 shuffles.
DEMBREAK_AVX2 void load_columns(const double* p, std::size_t k0, std::size_t k1, std::size_t k2, std::size_t k3,
                                __m256d& c0, __m256d& c1, __m256d& c2) {
  const __m256i xyz = _mm256_setr_epi64x(-1, -1, -1, 0);
  const __m256d r0 = _mm256_maskload_pd(p + k0, xyz), r1 = _mm256_maskload_pd(p + k1, xyz);
  const __m256d r2 = _mm256_maskload_pd(p + k2, xyz), r3 = _mm256_maskload_pd(p + k3, xyz);
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);  // x0 x1 z0 z1, y0 y1 – –
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
  c0 = _mm256_permute2f128_pd(t0, t2, 0x20);
  c1 = _mm256_permute2f128_pd(t1, t3, 0x20);
  c2 = _mm256_permute2f128_pd(t0, t2, 0x31);
}

/// Four rows of p, as columns, into o0, o1, o2 at l.
DEMBREAK_AVX2 void copy_columns(const double* p, std::size_t k0, std::size_t k1, std::size_t k2, std::size_t k3,
                                double* o0, double* o1, double* o2, std::size_t l) {
  __m256d c0, c1, c2;
  load_columns(p, k0, k1, k2, k3, c0, c1, c2);
  _mm256_storeu_pd(o0 + l, c0);
  _mm256_storeu_pd(o1 + l, c1);
  _mm256_storeu_pd(o2 + l, c2);
}

/// The inverse: the columns c0, c1, c2 at l (x, y, z of four rows) written to the rows at p + k0 …
/// p + k3, each as 128 bits (x, y) and 64 (z). Nothing else is written.
DEMBREAK_AVX2 void store_rows(const double* c0, const double* c1, const double* c2, std::size_t l, double* p,
                              std::size_t k0, std::size_t k1, std::size_t k2, std::size_t k3) {
  const __m256d x = _mm256_loadu_pd(c0 + l), y = _mm256_loadu_pd(c1 + l), z = _mm256_loadu_pd(c2 + l);
  const __m256d t0 = _mm256_unpacklo_pd(x, y), t1 = _mm256_unpackhi_pd(x, y);  // x0 y0 x2 y2, x1 y1 x3 y3
  const __m128d zl = _mm256_castpd256_pd128(z), zh = _mm256_extractf128_pd(z, 1);  // z0 z1, z2 z3
  _mm_storeu_pd(p + k0, _mm256_castpd256_pd128(t0));
  _mm_store_sd(p + k0 + 2, zl);
  _mm_storeu_pd(p + k1, _mm256_castpd256_pd128(t1));
  _mm_storeh_pd(p + k1 + 2, zl);
  _mm_storeu_pd(p + k2, _mm256_extractf128_pd(t0, 1));
  _mm_store_sd(p + k2 + 2, zh);
  _mm_storeu_pd(p + k3, _mm256_extractf128_pd(t1, 1));
  _mm_storeh_pd(p + k3 + 2, zh);
}

}  // namespace dembreak::simd_rows
#endif
