// Non-owning structure-of-arrays views of particles, bonds and the pressure grid: the data
// model every kernel works on. Any array a scene does not need may be null. Units are SI
// (metres, newtons per metre of thickness, pascals) unless a kernel says otherwise.
#pragma once
#include <cstdint>

#include "hydrofrac/exec/types.hpp"

namespace hf {

// Per-particle flags (bit set).
enum ParticleFlag : std::uint8_t {
  particle_fixed = 1u << 0,       // position prescribed (not relaxed)
  particle_boundary = 1u << 1,    // on the outer ring of the lattice
  particle_has_broken = 1u << 2,  // at least one of its springs has broken
};

template <class T>
struct ParticleViewT {
  T* x = nullptr;  T* y = nullptr;            // current position [m]
  T* x_prev = nullptr;  T* y_prev = nullptr;  // position at the start of the step [m]
  T* radius = nullptr;                        // mechanical radius r [m]
  T* fluid_radius = nullptr;                  // radius r_f for the solid fraction [m]
  T* fx = nullptr;  T* fy = nullptr;          // net force accumulator [N/m]
  T* fext_x = nullptr;  T* fext_y = nullptr;  // external force (seepage, loads) [N/m]
  std::uint8_t* flags = nullptr;
  index_t n = 0;
};
using ParticleView = ParticleViewT<real>;

// Springs: ends i < j, rest length L0, stiffness k, tensile strength f_c, broken flag.
template <class T>
struct BondViewT {
  const index_t* i = nullptr;  const index_t* j = nullptr;
  T* rest = nullptr;      // L0 [m]
  T* k = nullptr;         // stiffness [N/m per m of thickness]
  float* strength = nullptr;  // f_c [N/m]: stored in float at any T (a threshold drawn from
                              // a distribution; 7 digits are plenty, and it saves 4 B a bond)
  std::uint8_t* broken = nullptr;
  index_t n = 0;
};
using BondView = BondViewT<real>;

// The end of bond e that is not particle q (q must be one of its ends).
template <class T>
inline index_t other_end(BondViewT<T> b, index_t e, index_t q) {
  return b.i[e] ^ b.j[e] ^ q;
}

// The layout of a perfect triangular lattice (core's build_lattice), when the bonds are
// exactly that: particle (i, j) = j nx + i, i in [0, nx) along row j in [0, ny). The up
// neighbours of (i, j) are (i - 1 + s_j, j + 1) and (i + s_j, j + 1), s_j = shift0 ^ (j & 1).
// Bonds are numbered particle after particle, each particle's in the order: to (i + 1, j),
// then to the up neighbours that exist, (i - 1 + s_j) first. So every row but the top one
// owns 3 nx - 2 bonds, the top one nx - 1, and in the bulk every neighbour and bond index is a
// fixed offset from the particle (lattice_stencil.hpp). nx = 0: not such a lattice.
struct LatticeStencil {
  index_t nx = 0, ny = 0;
  index_t shift0 = 0;  // s_0, 0 or 1 (build_lattice: 0)
};

// Each particle's bonds in a fixed (CSR) order, for owner-computes gathers: entries
// first[p] .. first[p+1]-1 name bond[c], in increasing bond index; the other end of a bond
// comes from the bond's ends (other_end). `lattice` describes the bonds when they form a
// perfect lattice (nx = 0 otherwise): force kernels then take the stencil form, same bits.
struct IncidenceView {
  const index_t* first = nullptr;  // n_particles + 1 offsets
  const index_t* bond = nullptr;   // 2 * n_bonds entries
  index_t n = 0;                   // number of particles
  LatticeStencil lattice{};
};

// Row j's shift s_j and the index of its first bond (row j's bonds: those whose lower end is in
// row j).
constexpr index_t row_shift(LatticeStencil st, index_t j) { return st.shift0 ^ (j & 1); }
constexpr index_t row_first_bond(LatticeStencil st, index_t j) { return j * (3 * st.nx - 2); }

// The index of particle (i, j)'s own bond d (0: to (i + 1, j), 1: to the up neighbour
// (i - 1 + s_j, j + 1), 2: to (i + s_j, j + 1)); the bond must exist.
[[gnu::always_inline]] constexpr index_t own_bond(LatticeStencil st, index_t i, index_t j,
                                                 int d) {
  const index_t s = row_shift(st, j);
  const bool up = j + 1 < st.ny, east = i + 1 < st.nx, up_left = up && i - 1 + s >= 0;
  // bonds of the particles before i in the row: 3 i - 1 + s_j (particle 0 owns 2 + s_j), in
  // the top row one each
  const index_t before = !up ? i : i > 0 ? 3 * i - 1 + s : 0;
  return row_first_bond(st, j) + before + (d > 0 && east) + (d > 1 && up_left);
}

// f(e, o) for each bond e of particle q, o its other end, in increasing bond index (the CSR
// order): from the incidence lists ...
template <class T, class F>
inline void for_each_bond(BondViewT<T> b, IncidenceView inc, index_t q, F&& f) {
  for (index_t c = inc.first[q]; c < inc.first[q + 1]; ++c) {
    const index_t e = inc.bond[c];
    f(e, other_end(b, e, q));
  }
}
// ... or, the same pairs in the same order, from the perfect lattice st's fixed offsets (no
// index loads: at the lattice's edges, where the stencil kernels take one particle at a
// time, the incidence and bond-end arrays they do not otherwise read would miss the caches).
// The bonds in increasing index: the up bonds of the two down neighbours, (i - 1 + s_j) then
// (i + s_j), the one of the W neighbour, then q's own.
template <class T, class F>
[[gnu::always_inline]] inline void for_each_bond(BondViewT<T>, LatticeStencil st, index_t q,
                                                 F&& f) {
  const index_t nx = st.nx, j = q / nx, i = q - j * nx, s = row_shift(st, j);
  if (j > 0) {
    if (i - 1 + s >= 0) f(own_bond(st, i - 1 + s, j - 1, 2), q - nx - 1 + s);
    if (i + s < nx) f(own_bond(st, i + s, j - 1, 1), q - nx + s);
  }
  if (i > 0) f(own_bond(st, i - 1, j, 0), q - 1);
  if (i + 1 < nx) f(own_bond(st, i, j, 0), q + 1);
  if (j + 1 < st.ny) {
    if (i - 1 + s >= 0) f(own_bond(st, i, j, 1), q + nx - 1 + s);
    if (i + s < nx) f(own_bond(st, i, j, 2), q + nx + s);
  }
}

// Pressure grid: nodes (i, j), i in [0, nx), j in [0, ny), node (i, j) at
// (x0 + i*dx, y0 + j*dx), stored row-major at j*nx + i.
template <class T>
struct GridViewT {
  T* P = nullptr;               // excess pore pressure [Pa]
  T* porosity = nullptr;        // phi [-]
  T* permeability = nullptr;    // K [m^2]
  T* solid_fraction = nullptr;  // rho (after the 2D->3D factor) [-]
  T* vsx = nullptr;  T* vsy = nullptr;  // solid velocity [m/s]
  T* number_density = nullptr;  // tent-weighted particles per control area [1/m^2]
  index_t nx = 0, ny = 0;
  T dx = 0;                     // node spacing Delta [m]
  T x0 = 0, y0 = 0;             // position of node (0, 0) [m]
};
using GridView = GridViewT<real>;

}  // namespace hf
