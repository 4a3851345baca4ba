// Four-lane double vectors for kernels that run independent recurrences side by side (one
// line per lane), where the data of each line is contiguous and the lanes are far apart: a
// 4 x 4 block of four lines is loaded row by row and transposed in registers, instead of
// gathered. GCC and Clang vector extensions, where the target has AVX (one register per
// vector; -march=native here). Arithmetic on a vector is that of each lane, written in the
// scalar code's order (GCC forms the same fused multiply-adds in both, after vectorising;
// nothing is reassociated), so the users give the scalar code's bits: their tests compare
// them.
// Elsewhere (other compilers, targets without AVX) HF_SIMD4 is 0 and the users take their
// scalar code.
#pragma once
#include <cstddef>

#include "hydrofrac/exec/types.hpp"

#if (defined(__GNUC__) || defined(__clang__)) && defined(__AVX__)
#define HF_SIMD4 1
#else
#define HF_SIMD4 0
#endif

#if HF_SIMD4
#include <immintrin.h>
#endif

namespace hf::simd4 {

#if HF_SIMD4
using d4 = double __attribute__((vector_size(32)));
using m4 = long long __attribute__((vector_size(32)));  // a lane mask: all ones or zero

inline d4 splat(double v) { return d4{v, v, v, v}; }
inline bool any(m4 m) { return _mm256_movemask_pd(reinterpret_cast<__m256d>(m)) != 0; }
inline d4 sqrt(d4 v) { return reinterpret_cast<d4>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(v))); }

inline d4 load(const double* p) {
  d4 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
inline void store(double* p, d4 v) { __builtin_memcpy(p, &v, sizeof v); }

// Lanes from four separate places (the ragged end of a block).
inline d4 gather(const double* p, std::ptrdiff_t stride) {
  return d4{p[0], p[stride], p[2 * stride], p[3 * stride]};
}
// Lanes p[i[0]], .., p[i[3]] by four scalar loads, and an index the compiler must take as
// it is. GCC's vectoriser otherwise turns such lanes, and the index loads before them, into
// hardware gathers: on the Intel VM of 21 December (Ice Lake-SP) a gather of four doubles
// took 6.6 times as long as the four loads (csr_force_simd4.hpp 1.5x slower with them).
inline d4 load_lanes(const double* p, const index_t (&i)[4]) {
  const __m128d lo = _mm_loadh_pd(_mm_load_sd(p + i[0]), p + i[1]);
  const __m128d hi = _mm_loadh_pd(_mm_load_sd(p + i[2]), p + i[3]);
  return reinterpret_cast<d4>(_mm256_set_m128d(hi, lo));
}
inline index_t opaque(index_t v) {
  __asm__("" : "+r"(v));
  return v;
}
inline void scatter(double* p, std::ptrdiff_t stride, d4 v) {
  p[0] = v[0];
  p[stride] = v[1];
  p[2 * stride] = v[2];
  p[3 * stride] = v[3];
}

// In place: rows a, b, c, d become the columns (a[i] <- old row i's element 0, ...).
inline void transpose(d4& a, d4& b, d4& c, d4& d) {
  const d4 t0 = __builtin_shufflevector(a, b, 0, 4, 2, 6);
  const d4 t1 = __builtin_shufflevector(a, b, 1, 5, 3, 7);
  const d4 t2 = __builtin_shufflevector(c, d, 0, 4, 2, 6);
  const d4 t3 = __builtin_shufflevector(c, d, 1, 5, 3, 7);
  a = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
  b = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
  c = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
  d = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
}

// A 4 x 4 block: v[i] <- element i of the four rows a, a + stride, a + 2 stride, a + 3 stride
// (four consecutive elements each); and back.
inline void load_transposed(const double* a, std::ptrdiff_t stride, d4 (&v)[4]) {
  for (int i = 0; i < 4; ++i) v[i] = load(a + i * stride);
  transpose(v[0], v[1], v[2], v[3]);
}
inline void store_transposed(double* a, std::ptrdiff_t stride, d4 (&v)[4]) {
  transpose(v[0], v[1], v[2], v[3]);
  for (int i = 0; i < 4; ++i) store(a + i * stride, v[i]);
}
#endif

}  // namespace hf::simd4
