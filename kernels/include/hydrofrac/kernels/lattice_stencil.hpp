// Net spring forces on a perfect triangular lattice (LatticeStencil, views.hpp) in stencil
// form: in the bulk every neighbour and bond index is a fixed offset along a row, so the loop
// over columns vectorises where the CSR gathers of lattice_forces.hpp do not. The same
// per-bond formula (spring_scale) and summation order (increasing bond index) as
// bond_forces + gather_bond_forces_max_dot: the same bits. Edge columns and the bottom and top
// rows take the gather one particle at a time, from the lattice's offsets (for_each_bond,
// views.hpp: the CSR order without its index loads). No bond-sized scratch: each bond's scale
// is computed once into a tile on the stack (the up bonds of the row below a group of rows
// twice). In double, where the target has AVX, the bulk rows run in explicit vectors
// (stencil_row_simd4.hpp), the same bits again; elsewhere, and for the ends of a row, the two
// loops below that GCC vectorises.
#pragma once
#include <algorithm>
#include <cmath>
#include <type_traits>

#include "hydrofrac/exec/parallel.hpp"
#include "hydrofrac/kernels/cg_passes_simd4.hpp"
#include "hydrofrac/kernels/lattice_forces.hpp"
#include "hydrofrac/kernels/stencil_edges_simd4.hpp"
#include "hydrofrac/kernels/stencil_row_simd4.hpp"
#include "hydrofrac/kernels/views.hpp"

namespace hf {

// Host check, serial: the bonds (ends bi < bj, n_bonds) are exactly the lattice st over
// n_particles, in its bond order.
inline bool stencil_matches(LatticeStencil st, const index_t* bi, const index_t* bj,
                            index_t n_bonds, index_t n_particles) {
  const long long nx = st.nx, ny = st.ny;
  if (nx < 2 || ny < 2 || (st.shift0 != 0 && st.shift0 != 1) || nx * ny != n_particles ||
      ny * (nx - 1) + (ny - 1) * (2 * nx - 1) != n_bonds)
    return false;
  index_t e = 0;
  auto is = [&](index_t q, index_t r) {
    if (bi[e] != q || bj[e] != r) return false;
    ++e;
    return true;
  };
  for (index_t j = 0; j < st.ny; ++j) {
    const index_t s = row_shift(st, j);
    for (index_t i = 0; i < st.nx; ++i) {
      const index_t q = j * st.nx + i;
      if (i + 1 < st.nx && !is(q, q + 1)) return false;
      if (j + 1 == st.ny) continue;
      if (i - 1 + s >= 0 && !is(q, q + st.nx - 1 + s)) return false;
      if (i + s < st.nx && !is(q, q + st.nx + s)) return false;
    }
  }
  return true;
}

// The lattice the bonds form, if they form one (either row shift; nx = 0 otherwise). The row
// length is the up neighbour of particle 0, its second bond's far end.
inline LatticeStencil find_lattice_stencil(const index_t* bi, const index_t* bj,
                                           index_t n_bonds, index_t n_particles) {
  if (n_bonds < 2 || bj[1] < 2 || n_particles % bj[1] != 0) return {};
  for (index_t s0 = 0; s0 < 2; ++s0) {
    const LatticeStencil st{bj[1], n_particles / bj[1], s0};
    if (stencil_matches(st, bi, bj, n_bonds, n_particles)) return st;
  }
  return {};
}

// Columns per tile and rows per work item of stencil_forces (its scratch: 6 tile-sized
// arrays on the stack, 197 KB in double, and stencil_own_scales' 12 KB; each work item
// recomputes the up bonds of the row below it). Every row of a tile starts its streams and
// its scalar ends afresh, so a tile spans a whole row up to 4096 columns (1.16e7 particles,
// nx = 3162, in one tile rather than 1024 + 1024 + 1024 + 86 columns: the cg iteration on
// the stencil 1.08-1.18x, the stencil force alone 1.00-1.12x, the sets disagreeing; paired, 24
// December; 2048 columns 1.03-1.10x; four even tiles of 790 0.87-0.94x; 1024 against 256 had
// made it 1.08-1.10x at 1.16e6 and 1.05x at 1.16e7 on 21 December).
inline constexpr index_t stencil_tile = 4096;
inline constexpr index_t stencil_rows = 16;

// Scales of row r's own bonds (r <= ny - 2) of particles c0 .. c0 + m - 1 (1 <= c0,
// c0 + m <= nx - 1): to E (se), to the up neighbours (i - 1 + s) (sa) and (i + s) (sb), in
// chunks of 512 particles. bf: the chunk's broken flags as T, so that the byte-wide flags do
// not set the vector length (64 lanes would leave long scalar remainders).
template <class T>
inline void stencil_own_scales(ParticleViewT<T> p, BondViewT<T> b, LatticeStencil st, index_t r,
                               index_t c0, index_t m, T* se, T* sa, T* sb) {
  constexpr index_t chunk = 512;
  const index_t nx = st.nx, s = row_shift(st, r), row = r * nx;
  const T* x = p.x;
  const T* y = p.y;
  const T* rest = b.rest;
  const T* k = b.k;
  T bf[3 * chunk];
  for (index_t a = 0; a < m; a += chunk) {
    const index_t mc = std::min(chunk, m - a), e0 = own_bond(st, c0 + a, r, 0);
    for (index_t c = 0; c < 3 * mc; ++c) bf[c] = b.broken[e0 + c] ? T(1) : T(0);
    auto scale = [=, &bf](index_t q, index_t o, index_t e) {
      const T dx = x[o] - x[q], dy = y[o] - y[q];
      return spring_scale(std::sqrt(dx * dx + dy * dy), rest[e0 + e], k[e0 + e],
                          bf[e] != T(0));
    };
#pragma omp simd
    for (index_t c = 0; c < mc; ++c) {
      const index_t q = row + c0 + a + c;
      se[a + c] = scale(q, q + 1, 3 * c);
      sa[a + c] = scale(q, q + nx - 1 + s, 3 * c + 1);
      sb[a + c] = scale(q, q + nx + s, 3 * c + 2);
    }
  }
}

// Spring forces on particles (t0 .. t1 - 1, j) of a bulk row (0 < j < ny - 1, 2 <= t0,
// t1 <= nx - 2) plus walls, body force and external force, into p.fx, p.fy, from the scales
// of row j - 1 (da, db) and row j (se, sa, sb) of particles from c0 = t0 - 1 on. The bonds in
// increasing index: the two down neighbours, W, E and the two up neighbours.
template <class T>
inline void stencil_gather(ParticleViewT<T> p, LatticeStencil st, const WallsT<T>& w,
                           BodyForceT<T> g, index_t j, index_t t0, index_t t1, const T* da,
                           const T* db, const T* se, const T* sa, const T* sb) {
  const index_t nx = st.nx, s = row_shift(st, j), row = j * nx, c0 = t0 - 1;
  const T* x = p.x;
  const T* y = p.y;
  T* fxo = p.fx;
  T* fyo = p.fy;
#pragma omp simd
  for (index_t i = t0; i < t1; ++i) {
    const index_t q = row + i, c = i - c0;
    const T xq = x[q], yq = y[q];
    T fx = 0, fy = 0;
    auto spring = [&](index_t o, T sc) {
      fx += sc * (x[o] - xq);
      fy += sc * (y[o] - yq);
    };
    spring(q - nx - 1 + s, db[c - 1 + s]);
    spring(q - nx + s, da[c + s]);
    spring(q - 1, se[c - 1]);
    spring(q + 1, se[c]);
    spring(q + nx - 1 + s, sa[c]);
    spring(q + nx + s, sb[c]);
    add_nonspring_forces(p, w, g, q, xq, yq, fx, fy);
    fxo[q] = fx;
    fyo[q] = fy;
  }
}

// Bulk rows j0 .. j1 - 1 (0 < j0, j1 < ny), columns 2 .. nx - 3, tile by tile: each row's
// own scales, computed once, serve its gather and then, as the row below, the next row's.
// `lanes`: the vectors' width where T is double and the target has vectors (simd4.hpp).
template <int lanes, class T>
inline void stencil_bulk_forces(ParticleViewT<T> p, BondViewT<T> b, LatticeStencil st,
                                const WallsT<T>& w, BodyForceT<T> g, index_t j0, index_t j1) {
  constexpr index_t n = stencil_tile + 2;
  T tile[2][3][n];  // per row: the scales to E, up (i - 1 + s), up (i + s)
  for (index_t t0 = 2; t0 < st.nx - 2; t0 += stencil_tile) {
    const index_t t1 = std::min(st.nx - 2, t0 + stencil_tile);
    const index_t c0 = t0 - 1, m = t1 - t0 + 2;  // particles c0 .. t1 of each row
    // Row r's own scales of particles c0 .. t1 into tile `cur`; with `forces`, also the
    // forces on its particles t0 .. t1 - 1 (the row below's scales in the other tile).
    auto row = [&](index_t r, int cur, bool forces) {
      const int below = cur ^ 1;
      T* const se = tile[cur][0];
      T* const sa = tile[cur][1];
      T* const sb = tile[cur][2];
      index_t done = 0;  // particles c0 .. c0 + done - 1 have their scales (and forces)
#if HF_SIMD4
      if constexpr (std::is_same_v<T, double> && lanes > 1) {
        // particle c0's scales, then particles c0 + 1 .. c0 + W nb in vector blocks of W lanes
        using D = simd4::dvec<lanes>;
        constexpr index_t W = lanes;
        const index_t nb = (m - 2) / W;
        if (nb > 0) {
          const index_t s = row_shift(st, r), e1 = own_bond(st, c0 + 1, r, 0);
          stencil_own_scales(p, b, st, r, c0, 1, se, sa, sb);
          auto blocks = [&](auto with_forces) {
            simd4::stencil_row_blocks<D, with_forces(), n>(p, b, st.nx, s, r * st.nx + c0, e1,
                                                           nb, w, g, tile[below][0],
                                                           tile[cur][0]);
          };
          if (forces)
            blocks(std::true_type{});
          else
            blocks(std::false_type{});
          done = W * nb + 1;
        }
      }
#endif
      if (done < m)
        stencil_own_scales(p, b, st, r, c0 + done, m - done, se + done, sa + done, sb + done);
      if (!forces) return;
      const index_t off = done > 0 ? done - 1 : 0;  // the first column still to gather: t0 + off
      stencil_gather(p, st, w, g, r, t0 + off, t1, tile[below][1] + off, tile[below][2] + off,
                     se + off, sa + off, sb + off);
    };
    row(j0 - 1, 0, false);
    for (index_t j = j0; j < j1; ++j) row(j, (j - j0 + 1) & 1, true);
  }
}

// Largest Cartesian component of the stored force over the free particles q0 .. q1 - 1 (0 if
// none): max_free_force's value on a part of the range.
template <class T>
inline T free_max_range(ParticleViewT<T> p, index_t q0, index_t q1) {
#if HF_SIMD4
  if constexpr (std::is_same_v<T, double>) return simd4::free_max_range(p, q0, q1);
#endif
  T acc = 0;
  for (index_t q = q0; q < q1; ++q) acc = MaxJoin{}(acc, free_force_max(p, q));
  return acc;
}

// Net force into p.fx, p.fy on rows j0 .. j1 - 1 of the lattice inc.lattice (nx > 0): the
// stencil in the bulk, the gather one particle at a time (each bond's scale computed on the
// spot; neighbours and bonds from the lattice's offsets: the CSR gather's order) on the
// bottom and top rows and the two columns at either end of the others. The same bits as
// bond_forces + gather_bond_forces. `lanes`: as stencil_bulk_forces.
template <int lanes = simd4::widest_lanes, class T>
inline void stencil_rows_forces(ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc,
                                const WallsT<T>& w, BodyForceT<T> g, index_t j0, index_t j1) {
  const LatticeStencil st = inc.lattice;
  // The gather on particles q0 + k stride, k < count (a run of stencil_edges_simd4.hpp):
  // four at a time where T is double and the target has vectors, the same bits.
  auto one_by_one = [&](index_t q0, index_t stride, index_t count) {
#if HF_SIMD4
    if constexpr (std::is_same_v<T, double> && lanes > 1) {
      simd4::stencil_edge_run(p, b, st, w, g, q0, stride, count);
      return;
    }
#endif
    for (index_t k = 0; k < count; ++k)
      gather_particle_force_direct(p, b, st, w, g, q0 + k * stride);
  };
  const bool bulk_columns = st.nx > 4;
  const index_t b0 = std::max<index_t>(j0, 1), b1 = std::min(j1, st.ny - 1);
  for (index_t j = j0; j < j1; ++j)
    if (j == 0 || j == st.ny - 1 || !bulk_columns) {  // whole rows: columns 2 .. nx - 2 alike
      const index_t row = j * st.nx, mid = std::max<index_t>(st.nx - 3, 0);
      one_by_one(row, 1, std::min<index_t>(st.nx, 2));
      one_by_one(row + 2, 1, mid);
      one_by_one(row + 2 + mid, 1, st.nx - 2 - mid);  // column nx - 1 (none if nx <= 2)
    }
  if (!bulk_columns || b0 >= b1) return;
  // The end columns of the bulk rows, by column and row parity (the same bonds).
  for (index_t i : {index_t(0), index_t(1), st.nx - 2, st.nx - 1})
    for (index_t first : {b0, b0 + 1})
      if (first < b1) one_by_one(first * st.nx + i, 2 * st.nx, (b1 - first + 1) / 2);
  stencil_bulk_forces<lanes>(p, b, st, w, g, b0, b1);
}

// stencil_rows_forces on the whole lattice, groups of stencil_rows rows in parallel.
template <int lanes = simd4::widest_lanes, class Space, class T>
void stencil_forces(Space s, ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc,
                    WallsT<T> w, BodyForceT<T> g) {
  parallel_for_rows(s, Extent2{inc.lattice.nx, inc.lattice.ny}, stencil_rows,
                    [=](index_t j0, index_t j1) {
                      stencil_rows_forces<lanes>(p, b, inc, w, g, j0, j1);
                    });
}

// gather_bond_forces_max_dot's result (p.fx, p.fy <- net force; returns max |F| over free
// particles and F . d, d may be null) on the lattice inc.lattice (inc.lattice.nx > 0). Without
// d the maximum is taken group by group in the force pass, while the group's forces are in
// cache (the same value: a maximum does not depend on the order); with d, F . d is summed
// after the pass in parallel_reduce's fixed blocks, for its bits. `lanes`: as
// stencil_bulk_forces.
template <int lanes = simd4::widest_lanes, class Space, class T>
MaxDot<T> stencil_forces_max_dot(Space s, ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc,
                                 WallsT<T> w, BodyForceT<T> g, const T* dx, const T* dy) {
  const LatticeStencil st = inc.lattice;
  if (!dx) {
    const T max = parallel_reduce_rows(
        s, Extent2{st.nx, st.ny}, stencil_rows,
        [=](index_t j0, index_t j1) {
          stencil_rows_forces<lanes>(p, b, inc, w, g, j0, j1);
          return free_max_range(p, j0 * st.nx, j1 * st.nx);
        },
        T(0), MaxJoin{});
    return MaxDot<T>{max, T(0)};
  }
  stencil_forces<lanes>(s, p, b, inc, w, g);
#if HF_SIMD4
  if constexpr (std::is_same_v<T, double>)
    return parallel_reduce_blocks(
        s, p.n,
        [=](index_t lo, index_t hi) {
          return simd4::free_max_dot_range<simd4::widest_lanes>(p, dx, dy, lo, hi);
        },
        MaxDot<T>{}, MaxDotJoin{});
#endif
  return parallel_reduce(
      s, p.n, [=](index_t q) { return free_max_dot(p, dx, dy, q); }, MaxDot<T>{}, MaxDotJoin{});
}

}  // namespace hf
