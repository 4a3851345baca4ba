// The bulk rows of the stencil force (lattice_stencil.hpp) in explicit double vectors
// (simd4.hpp), four or eight particles per step (eight where the target has AVX-512: 1.17x in
// cache, 1.0-1.07x at 10^6-10^7 particles on the Zen 5 VM, 22 December): one loop computes a
// block's own bond scales and the previous block's net force, where GCC's vectorised form runs
// the scales and the gather as two loops. The square roots and divisions of one block thus
// overlap the gather of the other (the whole stencil force: 1.1-1.8x faster, 21 December,
// docs/performance-log.md). Per lane the same operations in the same order as spring_scale
// and stencil_gather: the same bits. Broken bonds and wall contacts are tested a block at a
// time, and their selects skipped where none is in reach. And the largest free force of a
// range, for the pass's fused max |F|.
#pragma once
#include "hydrofrac/kernels/lattice_forces.hpp"
#include "hydrofrac/kernels/simd4.hpp"
#include "hydrofrac/kernels/views.hpp"
#include "hydrofrac/kernels/wall_force_simd4.hpp"

#if HF_SIMD4
#include <immintrin.h>

#include <cstdint>
#include <cstring>

namespace hf::simd4 {

// Twelve consecutive values v[0 .. 11] (four particles' interleaved bonds) as their three
// directions: o0 = v[0, 3, 6, 9], o1 = v[1, 4, 7, 10], o2 = v[2, 5, 8, 11]. Pairs loaded into
// the halves of three vectors, (0 1 | 6 7), (2 3 | 8 9), (4 5 | 10 11), then one blend or
// in-lane shuffle per direction: no shuffle crosses the halves (twelve instructions fewer per
// block than de-interleaving three whole vectors; 1.04-1.08x on the whole stencil force,
// 21 December, docs/performance-log.md).
inline void every_third(const double* v, d4& o0, d4& o1, d4& o2) {
  const __m256d m0 = _mm256_loadu2_m128d(v + 6, v), m1 = _mm256_loadu2_m128d(v + 8, v + 2),
                m2 = _mm256_loadu2_m128d(v + 10, v + 4);
  o0 = reinterpret_cast<d4>(_mm256_blend_pd(m0, m1, 0b1010));
  o1 = reinterpret_cast<d4>(_mm256_shuffle_pd(m0, m2, 0b0101));
  o2 = reinterpret_cast<d4>(_mm256_blend_pd(m1, m2, 0b1010));
}
#if HF_SIMD8
// Twenty-four values (eight particles' bonds) as their three directions, o_d = v[d + 3 l]:
// three whole vectors and two two-source permutes per direction.
inline void every_third(const double* v, d8& o0, d8& o1, d8& o2) {
  const d8 a = load<d8>(v), b = load<d8>(v + 8), c = load<d8>(v + 16);
  o0 = __builtin_shufflevector(__builtin_shufflevector(a, b, 0, 3, 6, 9, 12, 15, 0, 0), c, 0, 1,
                               2, 3, 4, 5, 10, 13);
  o1 = __builtin_shufflevector(__builtin_shufflevector(a, b, 1, 4, 7, 10, 13, 0, 0, 0), c, 0, 1,
                               2, 3, 4, 8, 11, 14);
  o2 = __builtin_shufflevector(__builtin_shufflevector(a, b, 2, 5, 8, 11, 14, 0, 0, 0), c, 0, 1,
                               2, 3, 4, 9, 12, 15);
}
#endif

// The scale, as spring_scale, of a vector of bonds with other-end offsets (dx, dy); `broken`:
// the bonds' flags as lane masks, or null where none of them is broken.
template <class D>
inline D spring_scale_lanes(D dx, D dy, D rest, D k, const mask_of<D>* broken) {
  const D len = simd4::sqrt(dx * dx + dy * dy);
  const D stretch = len - rest;
  D f = k * stretch;
  if (broken) f = (*broken & ~(stretch < D{})) ? D{} : f;
  return len > D{} ? f / len : D{};
}

// Bulk row j's particles c0 + 1 .. c0 + W nb (q0 = j nx + c0: particle c of the tile is
// q0 + c), W = lanes<D> per step: their own bond scales into the tile `own` (row order from
// bond e1 of particle 1 on: E, up (i - 1 + s), up (i + s); se, sa, sb = own, own + n,
// own + 2 n, entries [1, W nb]) and, with `forces`, their net force (springs, walls, body
// force, external force) from those, se[0] and the row below's scales da, db = below + n,
// below + 2 n (indexed like stencil_gather's): one base pointer per tile, the parts at fixed
// offsets from it.
// Software-pipelined: each step computes one block's scales and the previous block's forces,
// which depend on each other only across steps.
template <class D, bool forces, std::ptrdiff_t n>
inline void stencil_row_blocks(ParticleViewT<double> p, BondViewT<double> b, index_t nx,
                               index_t s, index_t q0, index_t e1, index_t nb,
                               const WallsT<double>& w, BodyForceT<double> g,
                               const double* below, double* own) {
  double* const se = own;
  double* const sa = own + n;
  double* const sb = own + 2 * n;
  const double* const x0 = p.x + q0;
  const double* const y0 = p.y + q0;
  const double* const xu = x0 + nx - 1 + s;  // up neighbours: xu[c], xu[c + 1]
  const double* const yu = y0 + nx - 1 + s;
  const double* const xd = x0 - nx - 1 + s;  // down neighbours: xd[c], xd[c + 1]
  const double* const yd = y0 - nx - 1 + s;
  const double* const rest = b.rest + e1 - 3;  // particle c's bonds from index 3 c
  const double* const kk = b.k + e1 - 3;
  const std::uint8_t* const broken = b.broken + e1 - 3;
  double* const fxo = p.fx + q0;
  double* const fyo = p.fy + q0;
  const double* const rad = p.radius + q0;
  const double* const ex = p.fext_x ? p.fext_x + q0 : nullptr;
  const double* const ey = p.fext_y ? p.fext_y + q0 : nullptr;
  const double* const db_c = below + 2 * n - 1 + s;  // the row below's scales of particle c's
  const double* const da_c = below + n + s;          // down bonds
  const WallsT<double> wl = w;
  using M = mask_of<D>;
  constexpr int W = lanes<D>;
  const D gx = splat_as<D>(g.fx), gy = splat_as<D>(g.fy);

  // The scales of particles c .. c + W - 1 into the tile; returns the E ones.
  auto scales = [=](std::ptrdiff_t c) __attribute__((always_inline)) {
    const std::ptrdiff_t e = 3 * c;
    M br[3];
    const bool any_broken = any_byte<3 * W>(broken + e);
    if (any_broken) {
      for (int d = 0; d < 3; ++d)
        for (int l = 0; l < W; ++l) br[d][l] = broken[e + 3 * l + d] ? -1 : 0;
    }
    D r[3], k[3];
    every_third(rest + e, r[0], r[1], r[2]);
    every_third(kk + e, k[0], k[1], k[2]);
    const D xq = load<D>(x0 + c), yq = load<D>(y0 + c);
    const D ce = spring_scale_lanes(load<D>(x0 + c + 1) - xq, load<D>(y0 + c + 1) - yq, r[0],
                                    k[0], any_broken ? &br[0] : nullptr);
    const D ca = spring_scale_lanes(load<D>(xu + c) - xq, load<D>(yu + c) - yq, r[1], k[1],
                                    any_broken ? &br[1] : nullptr);
    const D cb = spring_scale_lanes(load<D>(xu + c + 1) - xq, load<D>(yu + c + 1) - yq, r[2],
                                    k[2], any_broken ? &br[2] : nullptr);
    store(se + c, ce);
    store(sa + c, ca);
    store(sb + c, cb);
    return ce;
  };
  // The net force on particles c .. c + W - 1 (their scales in the tile; cw, ce: the W and E
  // ones). The bonds in increasing index: the two down neighbours, W, E and the two up ones.
  auto gather = [=](std::ptrdiff_t c, D cw, D ce) __attribute__((always_inline)) {
    const D xq = load<D>(x0 + c), yq = load<D>(y0 + c);
    const D ca = load<D>(sa + c), cb = load<D>(sb + c), d0 = load<D>(db_c + c),
            d1 = load<D>(da_c + c);
    D fx{}, fy{};
    fx += d0 * (load<D>(xd + c) - xq);
    fy += d0 * (load<D>(yd + c) - yq);
    fx += d1 * (load<D>(xd + c + 1) - xq);
    fy += d1 * (load<D>(yd + c + 1) - yq);
    fx += cw * (load<D>(x0 + c - 1) - xq);
    fy += cw * (load<D>(y0 + c - 1) - yq);
    fx += ce * (load<D>(x0 + c + 1) - xq);
    fy += ce * (load<D>(y0 + c + 1) - yq);
    fx += ca * (load<D>(xu + c) - xq);
    fy += ca * (load<D>(yu + c) - yq);
    fx += cb * (load<D>(xu + c + 1) - xq);
    fy += cb * (load<D>(yu + c + 1) - yq);
    if (wl.active) add_wall_force_lanes(wl, xq, yq, load<D>(rad + c), fx, fy);
    fx += gx;
    fy += gy;
    if (ex) fx += load<D>(ex + c);
    if (ey) fy += load<D>(ey + c);
    store(fxo + c, fx);
    store(fyo + c, fy);
  };

  D pse{};  // last lane: the W scale of the next gathered block's first
  pse[W - 1] = se[0];
  D ce = scales(1);
  const std::ptrdiff_t end = W * std::ptrdiff_t(nb) + 1;
  for (std::ptrdiff_t c = 1 + W; c < end; c += W) {
    const D cn = scales(c);
    if constexpr (forces) gather(c - W, shift_in(pse, ce), ce);
    pse = ce;
    ce = cn;
  }
  if constexpr (forces) gather(end - W, shift_in(pse, ce), ce);
}

// free_max_range (lattice_stencil.hpp) in four lanes: the largest |fx| or |fy| of the free
// particles q0 .. q1 - 1, 0 if none.
inline double free_max_range(ParticleViewT<double> p, index_t q0, index_t q1) {
  d4 acc{};
  index_t q = q0;
  for (; q + 4 <= q1; q += 4) {
    const d4 ax = fabs(load(p.fx + q)), ay = fabs(load(p.fy + q));
    d4 v = ax < ay ? ay : ax;
    if (p.flags && any_byte<4>(p.flags + q))
      v = flag_lanes<d4>(p.flags + q, particle_fixed) ? d4{} : v;
    acc = acc < v ? v : acc;
  }
  double r = 0;
  for (int l = 0; l < 4; ++l) r = MaxJoin{}(r, acc[l]);
  for (; q < q1; ++q) r = MaxJoin{}(r, free_force_max(p, q));
  return r;
}

}  // namespace hf::simd4
#endif
