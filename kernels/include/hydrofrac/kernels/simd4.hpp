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
// Where the target also has AVX-512 (HF_SIMD8), eight-lane vectors d8 as well: kernels
// written for any width (a vector type D and the helpers below that take it) can run eight
// lanes there (widest_lanes). On the Zen 5 VM of 22 December a zmm square root or division
// issued as often as a ymm one, so eight lanes halve the divider's time per lane
// (docs/performance-log.md).
#pragma once
#include <cstddef>
#include <cstdint>

#include "hydrofrac/exec/types.hpp"

#if (defined(__GNUC__) || defined(__clang__)) && defined(__AVX__)
#define HF_SIMD4 1
#else
#define HF_SIMD4 0
#endif

#if HF_SIMD4 && defined(__AVX512F__)
#define HF_SIMD8 1
#else
#define HF_SIMD8 0
#endif

#if HF_SIMD4
#include <immintrin.h>
#endif

namespace hf::simd4 {

// The most double lanes a vector of the target holds (1: no vectors, the scalar code). The
// kernels written for any width take their width as a template parameter defaulting to this,
// so that the tests can run the narrower ones too.
inline constexpr int widest_lanes = HF_SIMD8 ? 8 : HF_SIMD4 ? 4 : 1;
// The sor sweep's widths (sor_stencil_simd4.hpp, relax.hpp's sor_sweep). Colour after colour,
// where the sweep streams every array from memory: four lanes, or none; eight were 0.85-0.92x
// as fast there at 10^6 particles and more. The wavefront, whose blocks stay in cache: the
// widest, 1.2-1.3x faster in eight lanes at 11 500 particles and up to 1.15x at 10^7 (the
// Zen 5 VM, 22 December; the log).
inline constexpr int sor_lanes = HF_SIMD4 ? 4 : 1;
inline constexpr int sor_front_lanes = widest_lanes;

#if HF_SIMD4
using d4 = double __attribute__((vector_size(32)));
using m4 = long long __attribute__((vector_size(32)));  // a lane mask: all ones or zero

inline bool any(m4 m) { return _mm256_movemask_pd(reinterpret_cast<__m256d>(m)) != 0; }
inline d4 sqrt(d4 v) { return reinterpret_cast<d4>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(v))); }

#if HF_SIMD8
using d8 = double __attribute__((vector_size(64)));
using m8 = long long __attribute__((vector_size(64)));
inline bool any(m8 m) {
  const __m512i v = reinterpret_cast<__m512i>(m);
  return _mm512_test_epi64_mask(v, v) != 0;
}
inline d8 sqrt(d8 v) { return reinterpret_cast<d8>(_mm512_sqrt_pd(reinterpret_cast<__m512d>(v))); }
#endif

// The vector type of W double lanes (W = 4, or 8 where HF_SIMD8).
template <int W>
struct lanes_type {
  static_assert(W == 4, "vectors of 4 double lanes, or of 8 where HF_SIMD8");
  using type = d4;
};
#if HF_SIMD8
template <>
struct lanes_type<8> {
  using type = d8;
};
#endif
template <int W>
using dvec = typename lanes_type<W>::type;

// For a vector type D of either width: its lanes, its mask type, a value in every lane, and
// (load, store) its lanes' consecutive values. Eight lanes are loaded and stored as two
// halves: the kernels' rows start at any offset, so one 64-byte access nearly always spans
// two cache lines (the stencil force with whole 64-byte loads: 0.73-0.77x at 10^6 particles,
// the log of 22 December).
template <class D>
inline constexpr int lanes = sizeof(D) / sizeof(double);
template <class D>
struct mask_type {
  using type = m4;
};
#if HF_SIMD8
template <>
struct mask_type<d8> {
  using type = m8;
};
#endif
template <class D>
using mask_of = typename mask_type<D>::type;
// (splat_as: an initialiser of W copies, which GCC takes as one broadcast; a loop over the
// lanes became a masked broadcast per lane, eight instructions and a mask load each, the
// lanes in one dependency chain: the vector preconditioner with walls 1.4x faster without,
// the log of 24 December.)
template <class D>
inline D splat_as(double v) {
  if constexpr (lanes<D> == 4) {
    return D{v, v, v, v};
  } else {
    static_assert(lanes<D> == 8);
    return D{v, v, v, v, v, v, v, v};
  }
}
template <class D = d4>
inline D load(const double* p) {
#if HF_SIMD8
  if constexpr (sizeof(D) == 64) {
    const __m512d v = _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_loadu_pd(p)),
                                         _mm256_loadu_pd(p + 4), 1);
    return reinterpret_cast<D>(v);
  }
#endif
  D v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
template <class D>
inline void store(double* p, D v) {
#if HF_SIMD8
  if constexpr (sizeof(D) == 64) {
    const __m512d u = reinterpret_cast<__m512d>(v);
    _mm256_storeu_pd(p, _mm512_castpd512_pd256(u));
    _mm256_storeu_pd(p + 4, _mm512_extractf64x4_pd(u, 1));
    return;
  }
#endif
  __builtin_memcpy(p, &v, sizeof v);
}
// Whether any of the n bytes from p (n a multiple of 4) is not zero.
template <int n>
inline bool any_byte(const unsigned char* p) {
  std::uint64_t a = 0;
  for (int i = 0; i + 8 <= n; i += 8) {
    std::uint64_t v;
    __builtin_memcpy(&v, p + i, 8);
    a |= v;
  }
  if constexpr (n % 8 == 4) {
    std::uint32_t v;
    __builtin_memcpy(&v, p + n - 4, 4);
    a |= v;
  }
  return a != 0;
}
// A lane mask of D's lanes from as many bytes at p: lane l set where p[l] is not zero.
template <class D>
inline mask_of<D> nonzero_bytes(const std::uint8_t* p) {
#if HF_SIMD8
  if constexpr (sizeof(D) == 64) {
    std::uint64_t u;
    __builtin_memcpy(&u, p, 8);
    const __m512i v = _mm512_cvtepu8_epi64(_mm_cvtsi64_si128(static_cast<long long>(u)));
    return reinterpret_cast<m8>(v) != 0;
  }
#endif
#if defined(__AVX2__)
  if constexpr (sizeof(D) == 32) {
    std::uint32_t u;
    __builtin_memcpy(&u, p, 4);
    const __m256i v = _mm256_cvtepu8_epi64(_mm_cvtsi32_si128(static_cast<int>(u)));
    return reinterpret_cast<m4>(v) != 0;
  }
#endif
  mask_of<D> m;
  for (int l = 0; l < lanes<D>; ++l) m[l] = p[l] != 0 ? -1 : 0;
  return m;
}
// A lane mask of D's lanes from as many flag bytes at p: lane l set where p[l] has `bit`.
template <class D>
inline mask_of<D> flag_lanes(const std::uint8_t* p, std::uint8_t bit) {
  std::uint8_t f[lanes<D>];
  for (int l = 0; l < lanes<D>; ++l) f[l] = p[l] & bit;
  return nonzero_bytes<D>(f);
}
// |v| per lane (the sign bit cleared, as std::fabs).
template <class D>
inline D fabs(D v) {
  using M = mask_of<D>;
  return reinterpret_cast<D>(reinterpret_cast<M>(v) & (M{} + 0x7fffffffffffffffLL));
}
// A deterministic reduction's fold over values that come W at a time: each lane's value
// joined into the sum in lane order, the first value starting it, as parallel_reduce folds
// a block one element after the other (so a kernel that computes its elements in lanes
// keeps the bits of its scalar fold). Acc: a struct of two values; join: the reduction's.
template <class Acc, class Join>
struct InOrderFold {
  Acc acc{};
  bool first = true;
  void add(Acc v) {
    acc = first ? v : Join{}(acc, v);
    first = false;
  }
  template <class D>
  void add_lanes(D a, D b) {
    for (int l = 0; l < lanes<D>; ++l) add(Acc{a[l], b[l]});
  }
};

// {prev's last lane, cur's lanes 0 .. W - 2}: each lane's left neighbour in a run of blocks.
inline d4 shift_in(d4 prev, d4 cur) { return __builtin_shufflevector(prev, cur, 3, 4, 5, 6); }
#if HF_SIMD8
inline d8 shift_in(d8 prev, d8 cur) {
  return __builtin_shufflevector(prev, cur, 7, 8, 9, 10, 11, 12, 13, 14);
}
// Lanes 0 .. 3 of lo, then those of hi.
inline d8 concat(d4 lo, d4 hi) { return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7); }
#endif

// Lanes from separate places (the ragged end of a block): lane l is p[l stride].
template <class D = d4>
inline D gather(const double* p, std::ptrdiff_t stride) {
  D v;
  for (int l = 0; l < lanes<D>; ++l) v[l] = p[l * stride];
  return v;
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
#if HF_SIMD8
// Eight lanes as two four-lane halves joined, not eight inserts into one zmm register: the
// eight-lane sor wavefront against the four-lane one ran 0.88-0.92x at >= 10^6 particles with
// the inserts, 1.05-1.10x with the halves (the Zen 5 VM, 22 December; the log).
template <>
inline d8 gather<d8>(const double* p, std::ptrdiff_t stride) {
  return concat(gather<d4>(p, stride), gather<d4>(p + 4 * stride, stride));
}
#endif
// Lanes v[idx[0]], .., v[idx[W - 1]] of any width: load_lanes on four indices at a time
// (eight lanes as two halves joined, as gather<d8>).
template <class D>
inline D load_at(const double* v, const index_t* idx) {
  if constexpr (lanes<D> == 4) {
    const index_t i[4] = {opaque(idx[0]), opaque(idx[1]), opaque(idx[2]), opaque(idx[3])};
    return load_lanes(v, i);
  } else {
    static_assert(lanes<D> == 8);
#if HF_SIMD8
    return concat(load_at<d4>(v, idx), load_at<d4>(v, idx + 4));
#endif
  }
}

template <class D>
inline void scatter(double* p, std::ptrdiff_t stride, D v) {
  for (int l = 0; l < lanes<D>; ++l) p[l * stride] = v[l];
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
