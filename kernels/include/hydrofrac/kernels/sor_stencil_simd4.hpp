// The sor colour sweep (relax_kernels.hpp) on the perfect lattice, in explicit four-lane
// double vectors (simd4.hpp). A colour class of the triangular lattice's 3-colouring holds
// every third particle of a row, so four members q, q + 3, q + 6, q + 9 of a bulk row move
// together in one vector, and eight in two vectors written side by side, so that their
// dependency chains overlap (21 December, against one vector at a time: the whole sweep
// 1.25-1.7x faster by minimums, 1.07-1.46x by medians). Their positions and their neighbours'
// come from three rows of twelve consecutive values each, de-interleaved (every_third); their
// bonds are fixed offsets, nine bonds apart. Per lane the same operations in the same order
// as sor_member_step (sor_step.hpp): the same bits. A run in which one member touches a wall,
// would step into one, or has no spring acting takes sor_member_step instead, as do the
// members outside the bulk and those no run covers. The whole sor sweep: 1.9-2.2x faster
// than sor_member_step alone (docs/performance-log.md).
// Written for any width W (four lanes, or eight where the target has AVX-512: runs of 3 W
// columns; eight lanes take one vector a run, two were slower). sor_sweep's wavefront takes
// the widest (simd4::sor_front_lanes), colour after colour four (simd4::sor_lanes): on the
// Zen 5 VM of 22 December eight lanes ran the wavefront, whose blocks stay in cache,
// 1.23-1.27x faster at 11 500 particles and 1.05-1.10x at 1.16 10^6, but the sweeps that
// stream every array from memory 0.85-0.92x as fast (the log); the unit tests run both.
#pragma once
#include "hydrofrac/kernels/lattice_forces.hpp"
#include "hydrofrac/kernels/lattice_stencil.hpp"
#include "hydrofrac/kernels/simd4.hpp"
#include "hydrofrac/kernels/sor_move_simd4.hpp"
#include "hydrofrac/kernels/sor_step.hpp"
#include "hydrofrac/kernels/views.hpp"

#if HF_SIMD4
#include <immintrin.h>

#include <cstdint>
#include <cstring>
#include <type_traits>

namespace hf::simd4 {

// Lanes v[0], v[9], v[18], v[27] (lo) and v[1], v[10], v[19], v[28] (hi): a bond of each of
// four members three columns apart (three bonds per column) and the bond after it.
inline void every_ninth_pair(const double* v, d4& lo, d4& hi) {
  const __m256d m0 = _mm256_loadu2_m128d(v + 18, v), m1 = _mm256_loadu2_m128d(v + 27, v + 9);
  lo = reinterpret_cast<d4>(_mm256_unpacklo_pd(m0, m1));
  hi = reinterpret_cast<d4>(_mm256_unpackhi_pd(m0, m1));
}
#if HF_SIMD8
// The same for eight members: lanes v[9 l] (lo) and v[9 l + 1] (hi), l = 0 .. 7.
inline void every_ninth_pair(const double* v, d8& lo, d8& hi) {
  d4 lo0, hi0, lo1, hi1;
  every_ninth_pair(v, lo0, hi0);
  every_ninth_pair(v + 36, lo1, hi1);
  lo = concat(lo0, lo1);
  hi = concat(hi0, hi1);
}
#endif

// sor_member_step of the W V members q + 3 l, l = 0 .. W V - 1, of bulk row j, i the column
// of q (1 <= j <= ny - 2, 2 <= i, i + 3 W V - 3 <= nx - 3: every read lies in rows j - 1 ..
// j + 1, and the bond to W is the E one of the column before, which column 0 of a row with
// s = 0 lacks), in V vectors of W = lanes<D> lanes (vector v: members q + 3 W v + 3 l,
// l = 0 .. W - 1), each step of the V vectors written together so that their dependency
// chains overlap. On
// success moves them, sets their move lengths (moved[v] lane l) and returns true; otherwise
// (a lane touches a wall, would step into one, or has no spring acting) writes nothing and
// returns false.
template <class D, int V>
[[gnu::always_inline]] inline bool sor_stencil_block(const ParticleViewT<double>& p,
                                                     const BondViewT<double>& b,
                                                     LatticeStencil st, const WallsT<double>& w,
                                                     BodyForceT<double> g, index_t q, index_t i,
                                                     index_t j, double omega,
                                                     double cap_fraction, D (&moved)[V]) {
  using M = mask_of<D>;
  constexpr int W = lanes<D>;
  const index_t nx = st.nx, s = row_shift(st, j);
  // q's bonds: to W (eb), E (eb + 3), up (i - 1 + s) (eb + 4), up (i + s) (eb + 5); to its
  // down neighbours (i - 1 + s) (ed) and (i + s) (ed + 2), the up bonds of the row below.
  // Member q + 3 l's are 9 l further on.
  const index_t eb = own_bond(st, i - 1, j, 0);
  const index_t ed = own_bond(st, i - 1 + s, j - 1, 2);
  const std::uint8_t* const brk = b.broken;
  std::uint64_t any_broken = 0;
#pragma GCC unroll 16
  for (int l = 0; l < W * V; ++l) {
    std::uint64_t f8;
    std::uint32_t f4;
    std::memcpy(&f8, brk + eb + 9 * l, 8);
    std::memcpy(&f4, brk + ed + 9 * l, 4);
    any_broken |= (f8 & 0x0000ffffff0000ffull) | (f4 & 0x00ff00ffu);
  }
  // neighbours in bond order: down (2), W, E, up (2)
  D xq[V], yq[V], x[V][6], y[V][6], rest[V][6], k[V][6], unused;
  std::ptrdiff_t e[V][6];
#pragma GCC unroll 8
  for (int v = 0; v < V; ++v) {
    const index_t o = q + 3 * W * v;
    every_third(p.x + o - 1, x[v][2], xq[v], x[v][3]);
    every_third(p.y + o - 1, y[v][2], yq[v], y[v][3]);
    every_third(p.x + o - nx - 1 + s, x[v][0], x[v][1], unused);
    every_third(p.y + o - nx - 1 + s, y[v][0], y[v][1], unused);
    every_third(p.x + o + nx - 1 + s, x[v][4], x[v][5], unused);
    every_third(p.y + o + nx - 1 + s, y[v][4], y[v][5], unused);
    const std::ptrdiff_t ebv = eb + 9 * W * v, edv = ed + 9 * W * v;
    const std::ptrdiff_t ev[6] = {edv, edv + 2, ebv, ebv + 3, ebv + 4, ebv + 5};
#pragma GCC unroll 8
    for (int d = 0; d < 6; ++d) e[v][d] = ev[d];
    every_ninth_pair(b.rest + ebv + 3, rest[v][3], rest[v][4]);
    every_ninth_pair(b.k + ebv + 3, k[v][3], k[v][4]);
#pragma GCC unroll 8
    for (int d : {0, 1, 2, 5}) {
      rest[v][d] = gather<D>(b.rest + ev[d], 9);
      k[v][d] = gather<D>(b.k + ev[d], 9);
    }
  }
  D fx[V] = {}, fy[V] = {}, ks[V] = {};
#pragma GCC unroll 8
  for (int d = 0; d < 6; ++d) {  // particle_force_at's springs, in its (CSR) order
#pragma GCC unroll 8
    for (int v = 0; v < V; ++v) {
      const D dx = x[v][d] - xq[v], dy = y[v][d] - yq[v];
      const D len = simd4::sqrt(dx * dx + dy * dy);
      const D stretch = len - rest[v][d];
      D f = k[v][d] * stretch;
      if (any_broken) {
        const std::uint8_t* const be = brk + e[v][d];
        M broken;
        for (int l = 0; l < W; ++l) broken[l] = be[9 * l] ? -1 : 0;
        f = (broken & ~(stretch < D{})) ? D{} : f;
        ks[v] = (~broken | (len < rest[v][d])) ? ks[v] + k[v][d] : ks[v];
      } else {
        ks[v] = ks[v] + k[v][d];
      }
      const M apart = len > D{};
      const D sc = f / len;
      fx[v] = apart ? fx[v] + sc * dx : fx[v];
      fy[v] = apart ? fy[v] + sc * dy : fy[v];
    }
  }
  M fail = {};
  D r[V];
#pragma GCC unroll 8
  for (int v = 0; v < V; ++v) {
    r[v] = gather<D>(p.radius + q + 3 * W * v, 3);
    if (w.active) {  // add_wall_force adds nothing: no lane touches a wall
      if (w.active & wall_left) fail |= splat_as<D>(w.left) - (xq[v] - r[v]) > D{};
      if (w.active & wall_right) fail |= (xq[v] + r[v]) - splat_as<D>(w.right) > D{};
      if (w.active & wall_bottom) fail |= splat_as<D>(w.bottom) - (yq[v] - r[v]) > D{};
      if (w.active & wall_top) fail |= (yq[v] + r[v]) - splat_as<D>(w.top) > D{};
    }
  }
  if (any(fail)) return false;
  D dx[V], dy[V], len[V];
#pragma GCC unroll 8
  for (int v = 0; v < V; ++v) {
    fx[v] += splat_as<D>(g.fx);
    fy[v] += splat_as<D>(g.fy);
    if (p.fext_x) fx[v] += gather<D>(p.fext_x + q + 3 * W * v, 3);
    if (p.fext_y) fy[v] += gather<D>(p.fext_y + q + 3 * W * v, 3);
    // no spring acting (free flight) or a step into a wall: sor_member_step's other branches
    fail |= sor_move_lanes(fx[v], fy[v], ks[v], ks[v], xq[v], yq[v], r[v], w, omega, cap_fraction,
                      dx[v], dy[v], len[v]);
  }
  if (any(fail)) return false;
#pragma GCC unroll 8
  for (int v = 0; v < V; ++v) {
    const index_t o = q + 3 * W * v;
    D nxq = xq[v] + dx[v], nyq = yq[v] + dy[v];
    if (p.flags) {
      unsigned any_fixed = 0;
      for (int l = 0; l < W; ++l) any_fixed |= p.flags[o + 3 * l];
      if (any_fixed & particle_fixed) {
        M fixed;
        for (int l = 0; l < W; ++l) fixed[l] = p.flags[o + 3 * l] & particle_fixed ? -1 : 0;
        nxq = fixed ? xq[v] : nxq;
        nyq = fixed ? yq[v] : nyq;
        len[v] = fixed ? D{} : len[v];
      }
    }
    scatter(p.x + o, 3, nxq);
    scatter(p.y + o, 3, nyq);
    moved[v] = len[v];
  }
  return true;
}

// sor_member_step on members[lo .. hi) in order (lattice stencil in inc.lattice), runs in
// vectors of `lanes` lanes; returns their move lengths folded left from the first
// (parallel_reduce's fold).
template <int lanes>
inline double sor_stencil_members(ParticleViewT<double> p, BondViewT<double> b,
                                  IncidenceView inc, const WallsT<double>& w,
                                  BodyForceT<double> g, const index_t* members, index_t lo,
                                  index_t hi, double omega, double cap_fraction) {
  const LatticeStencil st = inc.lattice;
  // The first member's length starts the fold, as parallel_reduce's f(lo).
  index_t m = lo;
  double acc = 0;
  bool first = true;
  auto fold = [&](double len) {
    acc = first ? len : MaxJoin{}(acc, len);
    first = false;
  };
  // Runs of W V members three columns apart in a bulk row: in vectors, or (one lane takes a
  // branch the vectors do not) all of them by sor_member_step.
  using D = dvec<lanes>;
  constexpr int W = lanes;
  auto run = [&](auto vectors, index_t q, index_t i, index_t j) {
    constexpr int V = decltype(vectors)::value;
    if (m + W * V > hi || i + 3 * W * V - 3 > st.nx - 3) return false;
    for (int l = 1; l < W * V; ++l)
      if (members[m + l] != q + 3 * l) return false;
    D moved[V];
    if (sor_stencil_block<D, V>(p, b, st, w, g, q, i, j, omega, cap_fraction, moved)) {
#pragma GCC unroll 8
      for (int v = 0; v < V; ++v)
        for (int l = 0; l < W; ++l) fold(moved[v][l]);
    } else {
      for (int l = 0; l < W * V; ++l)
        fold(sor_member_step(p, b, st, w, g, q + 3 * l, omega, cap_fraction));
    }
    m += W * V;
    return true;
  };
  while (m < hi) {
    const index_t q = members[m];
    const index_t j = q / st.nx, i = q - j * st.nx;
    if (j >= 1 && j <= st.ny - 2 && i >= 2) {
      // four lanes: two vectors a run, then one; eight: one (two were slower, the log)
      if ((W < 8 && run(std::integral_constant<int, 2>{}, q, i, j)) ||
          run(std::integral_constant<int, 1>{}, q, i, j))
        continue;
    }
    fold(sor_member_step(p, b, st, w, g, q, omega, cap_fraction));
    ++m;
  }
  return acc;
}

}  // namespace hf::simd4
#endif
