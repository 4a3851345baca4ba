// Net spring forces on a perfect triangular lattice (LatticeStencil, views.hpp) in stencil
// form: in the bulk every neighbour and bond index is a fixed offset along a row, so the loop
// over columns vectorises where the CSR gathers of lattice_forces.hpp do not. The same
// per-bond formula (spring_scale) and summation order (increasing bond index) as
// bond_forces + gather_bond_forces_max_dot: the same bits. Edge columns and the bottom and top
// rows take the CSR gather; no bond-sized scratch (each bond's scale is taken at both ends).
#pragma once
#include <algorithm>
#include <cmath>

#include "hydrofrac/exec/parallel.hpp"
#include "hydrofrac/kernels/lattice_forces.hpp"
#include "hydrofrac/kernels/views.hpp"

namespace hf {

constexpr index_t row_shift(LatticeStencil st, index_t j) { return st.shift0 ^ (j & 1); }
// Index of the first bond of row j (bonds of row j: those whose lower end is in row j).
constexpr index_t row_first_bond(LatticeStencil st, index_t j) { return j * (3 * st.nx - 2); }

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

// Columns per tile of stencil_row_forces (its scratch: 5 tile-sized arrays on the stack).
inline constexpr index_t stencil_tile = 256;

// Spring forces on particles (i0 .. i1-1, j) of a bulk row (0 < j < ny - 1, 2 <= i0,
// i1 <= nx - 2) plus walls, body force and external force, into p.fx, p.fy. Per tile of
// columns: the scales of row j's own bonds (E, and up to (i - 1 + s), (i + s)) and of row
// j - 1's up bonds, then the gather over the bonds in increasing index: the two down
// neighbours, W, E and the two up neighbours. Each loop vectorises over columns.
template <class T>
inline void stencil_row_forces(ParticleViewT<T> p, BondViewT<T> b, LatticeStencil st,
                               const WallsT<T>& w, BodyForceT<T> g, index_t j, index_t i0,
                               index_t i1) {
  const index_t nx = st.nx, s = row_shift(st, j), row = j * nx;
  // Bond of particle i of row j to its E neighbour: own + 3 i; up neighbours: + 1, + 2.
  const index_t own = row_first_bond(st, j) - 1 + s;
  const index_t below = row_first_bond(st, j - 1) - s;  // the same for row j - 1 (shift 1 - s)
  const T* x = p.x;
  const T* y = p.y;
  const T* rest = b.rest;
  const T* k = b.k;
  const std::uint8_t* broken = b.broken;
  T* fxo = p.fx;
  T* fyo = p.fy;
  auto scale = [=](index_t q, index_t o, index_t e) {
    const T dx = x[o] - x[q], dy = y[o] - y[q];
    return spring_scale(std::sqrt(dx * dx + dy * dy), rest[e], k[e], broken[e] != 0);
  };
  for (index_t t0 = i0; t0 < i1; t0 += stencil_tile) {
    const index_t t1 = std::min(i1, t0 + stencil_tile);
    // own[c - c0] for columns c0 = t0 - 1 .. t1 - 1; down[c - d0] for row j - 1's particles
    // d0 = t0 - 1 + s .. t1 + s - 1 (their up bonds reach columns t0 .. t1 - 1 of row j).
    T se[stencil_tile + 1], sa[stencil_tile + 1], sb[stencil_tile + 1];
    T da[stencil_tile + 1], db[stencil_tile + 1];
    const index_t c0 = t0 - 1, d0 = t0 - 1 + s, m = t1 - t0 + 1;
#pragma omp simd
    for (index_t c = 0; c < m; ++c) {
      const index_t q = row + c0 + c, e = own + 3 * (c0 + c);
      se[c] = scale(q, q + 1, e);
      sa[c] = scale(q, q + nx - 1 + s, e + 1);
      sb[c] = scale(q, q + nx + s, e + 2);
    }
#pragma omp simd
    for (index_t c = 0; c < m; ++c) {
      const index_t q = row - nx + d0 + c, e = below + 3 * (d0 + c);
      da[c] = scale(q, q + nx - s, e + 1);
      db[c] = scale(q, q + nx + 1 - s, e + 2);
    }
#pragma omp simd
    for (index_t i = t0; i < t1; ++i) {
      const index_t q = row + i, c = i - c0;
      const T xq = x[q], yq = y[q];
      T fx = 0, fy = 0;
      auto spring = [&](index_t o, T sc) {
        fx += sc * (x[o] - xq);
        fy += sc * (y[o] - yq);
      };
      spring(q - nx - 1 + s, db[i - 1 + s - d0]);
      spring(q - nx + s, da[i + s - d0]);
      spring(q - 1, se[c - 1]);
      spring(q + 1, se[c]);
      spring(q + nx - 1 + s, sa[c]);
      spring(q + nx + s, sb[c]);
      add_nonspring_forces(p, w, g, q, xq, yq, fx, fy);
      fxo[q] = fx;
      fyo[q] = fy;
    }
  }
}

// Net force on particles [lo, hi) into p.fx, p.fy: the stencil in the bulk, the CSR gather
// (with each bond's scale computed on the spot) elsewhere.
template <class T>
inline void stencil_forces_range(ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc,
                                 const WallsT<T>& w, BodyForceT<T> g, index_t lo, index_t hi) {
  const LatticeStencil st = inc.lattice;
  auto csr = [&](index_t a, index_t z) {
    for (index_t q = a; q < z; ++q)
      gather_particle_force_with(
          p, b, inc, [=](index_t e) { return bond_scale(p, b, e); }, w, g, q);
  };
  for (index_t q = lo; q < hi;) {
    const index_t j = q / st.nx, row = j * st.nx;
    const index_t end = std::min(hi, row + st.nx);
    const index_t a = std::max(q, row + 2), z = std::min(end, row + st.nx - 2);
    if (j == 0 || j == st.ny - 1 || a >= z) {
      csr(q, end);
    } else {
      csr(q, a);
      stencil_row_forces(p, b, st, w, g, j, a - row, z - row);
      csr(z, end);
    }
    q = end;
  }
}

// gather_bond_forces_max_dot's result (p.fx, p.fy <- net force; returns max |F| over free
// particles and F . d, d may be null) on the lattice inc.lattice (inc.lattice.nx > 0), in
// one pass and without scratch. Each reduction block computes its forces, then folds them.
template <class Space, class T>
MaxDot<T> stencil_forces_max_dot(Space s, ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc,
                                 WallsT<T> w, BodyForceT<T> g, const T* dx, const T* dy) {
  return parallel_reduce_blocks(
      s, p.n,
      [=](index_t lo, index_t hi) {
        stencil_forces_range(p, b, inc, w, g, lo, hi);
        MaxDot<T> acc = free_max_dot(p, dx, dy, lo);
        for (index_t q = lo + 1; q < hi; ++q) acc = MaxDotJoin{}(acc, free_max_dot(p, dx, dy, q));
        return acc;
      },
      MaxDot<T>{}, MaxDotJoin{});
}

}  // namespace hf
