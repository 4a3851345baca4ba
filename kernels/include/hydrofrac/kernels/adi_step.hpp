// One ADI time step of the pore-pressure equation (eq. 9) on a caller's own grid arrays:
// lagged coefficients, then two half steps (Peaceman-Rachford or backward-Euler splitting),
// each a batch of tridiagonal lines (pressure_adi.hpp); the coefficients are formed group by
// group inside the x half step (adi_coefficients_and_x_half_step, the same bits as a
// separate pass, 1.15-1.2x faster at 1024^2). Header-only, no allocation: the
// caller passes scratch of adi_step_scratch_size(nx, ny, slots) values. core's
// PressureSolver is a thin owner over adi_step (boundary bookkeeping, schemes, checks).
//
// Grid layout (GridViewT): node (i, j), i in [0, nx), j in [0, ny), row-major at j*nx + i,
// at (x0 + i dx, y0 + j dx); nx, ny >= 2, dx > 0 [m]. Fields: P excess pore pressure [Pa]
// (in: at time t, out: at t + dt), porosity phi in (0, 1], permeability K >= 0 [m^2],
// optional solid velocity vsx, vsy [m/s] (null: a rigid, still solid). The other GridView
// fields are not read. Sides without held nodes are no-flow; held nodes (fixed[n] = c > 0)
// are Dirichlet nodes that take the value values.v[c].
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "hydrofrac/exec/exec.hpp"
#include "hydrofrac/kernels/array_stagger.hpp"
#include "hydrofrac/kernels/pressure_adi.hpp"
#include "hydrofrac/kernels/views.hpp"

namespace hf {

enum class AdiMethod : int {
  peaceman_rachford,  // second order, unconditionally stable, not monotone (App. A)
  backward_euler,     // implicit x then implicit y: first order, monotone at any dt
};

template <class T>
struct AdiStepParamsT {
  T mu = T(1e-3);       // fluid viscosity [Pa s]
  T beta = T(4.5e-10);  // fluid compressibility [1/Pa]
  AdiMethod method = AdiMethod::peaceman_rachford;
  bool node_k = false;          // legacy operator (1 + beta P)(K/mu) lap P (App. A)
  bool solid_velocity = true;   // use vsx, vsy (when non-null) in eq. 9's source terms
  index_t slots = 8;            // parallel work items per half step (scratch per item; the
                                // result does not depend on it: 4 per thread balance the load)
};
using AdiStepParams = AdiStepParamsT<real>;

// Held (Dirichlet) nodes and sources of one step.
//  fixed[nx*ny]: 0 free, c in 1..max_fixed_codes-1 held at the FixedValues v[c] (required;
//                all zeros = no-flow on every side). adi_mark_sides writes side codes.
//  half, end: held values at t + dt/2 (the intermediate level of Peaceman-Rachford) and at
//             t + dt (backward Euler uses `end` for both levels) [Pa].
//  held_nodes[n_held]: the nodes with fixed != 0 (optional; null = scan all nodes).
//  injection[nx*ny]: volume source Q / V per node [1/s] (optional; > 0 injects).
template <class T>
struct AdiBoundaryT {
  const std::uint8_t* fixed = nullptr;
  FixedValues<T> half{}, end{};
  const index_t* held_nodes = nullptr;
  index_t n_held = 0;
  const T* injection = nullptr;
};
using AdiBoundary = AdiBoundaryT<real>;

// Scratch of one step: five node-sized arrays and the line scratch of the sweeps.
template <class T>
struct AdiStepScratchT {
  T* t_x = nullptr; T* t_y = nullptr; T* rc = nullptr; T* src = nullptr;  // nx*ny each
  T* p_star = nullptr;  // nx*ny: the intermediate level
  T* lines = nullptr;   // adi_line_scratch_size<Wx, Wy>(nx, ny, slots)
};
using AdiStepScratch = AdiStepScratchT<real>;

// Default lockstep widths (bench_fluid): the x sweep runs 8 rows in lockstep (two four-lane
// recurrences; on the Zen 5 VM 1.11-1.27x faster than 4, and than 16 but at 4096^2 on one
// thread, since the scratch pitch adi_separate_pitch); the y sweep eliminates a work item's
// adjacent columns together (its width is not used).
inline constexpr int adi_width_x = 8;
inline constexpr int adi_width_y = 8;

// Line scratch of both sweeps (the larger of the two; they run one after the other).
template <int Wx = adi_width_x, int Wy = adi_width_y>
constexpr std::ptrdiff_t adi_line_scratch_size(index_t nx, index_t ny, index_t slots) {
  const std::ptrdiff_t x = adi_scratch_size<Wx>(ny, nx, nx, slots);
  const std::ptrdiff_t y = adi_scratch_size<Wy>(nx, ny, 1, slots);
  return x > y ? x : y;
}
// Values of scratch adi_step needs (one block, carved by adi_step_scratch). The five
// node-sized arrays are staggered (array_stagger.hpp): with them 4 KiB apart, like the
// grid's, the step at 1024^2 ran 2.5x slower.
template <int Wx = adi_width_x, int Wy = adi_width_y>
constexpr std::ptrdiff_t adi_step_scratch_size(index_t nx, index_t ny, index_t slots) {
  return std::ptrdiff_t(5) * staggered_stride(std::ptrdiff_t(nx) * ny) +
         adi_line_scratch_size<Wx, Wy>(nx, ny, slots);
}
template <class T>
constexpr AdiStepScratchT<T> adi_step_scratch(T* block, index_t nx, index_t ny) {
  const std::ptrdiff_t m = staggered_stride(std::ptrdiff_t(nx) * ny);
  return {block, block + m, block + 2 * m, block + 3 * m, block + 4 * m, block + 5 * m};
}

// Side bits for adi_mark_sides.
enum AdiSideBit : unsigned { adi_west = 1u, adi_east = 2u, adi_south = 4u, adi_north = 8u };

// fixed[n] <- 0, then the Dirichlet sides in `sides` get codes 1 west (i = 0), 2 east
// (i = nx-1), 3 south (j = 0), 4 north (j = ny-1); corners take the south/north code.
// Set values.v[1..4] to the side pressures.
inline void adi_mark_sides(index_t nx, index_t ny, unsigned sides, std::uint8_t* fixed) {
  for (std::ptrdiff_t n = 0; n < std::ptrdiff_t(nx) * ny; ++n) fixed[n] = 0;
  for (index_t j = 0; j < ny; ++j) {
    if (sides & adi_west) fixed[std::ptrdiff_t(j) * nx] = 1;
    if (sides & adi_east) fixed[std::ptrdiff_t(j) * nx + nx - 1] = 2;
  }
  for (index_t i = 0; i < nx; ++i) {
    if (sides & adi_south) fixed[i] = 3;
    if (sides & adi_north) fixed[std::ptrdiff_t(ny - 1) * nx + i] = 4;
  }
}

// out[n] <- values.v[fixed[n]] at every held node (listed, or found by a scan).
template <class T>
inline void adi_set_held(const AdiBoundaryT<T>& bc, const FixedValues<T>& values, index_t nx,
                         index_t ny, T* out) {
  if (bc.held_nodes) {
    set_held_values(bc.held_nodes, bc.n_held, bc.fixed, values, out);
    return;
  }
  for (std::ptrdiff_t n = 0; n < std::ptrdiff_t(nx) * ny; ++n)
    if (bc.fixed[n] != 0) out[n] = values.v[bc.fixed[n]];
}

// Host-side argument check (no exceptions): nullptr if adi_step may run, else the reason.
// Does not scan field values (phi > 0, K >= 0, finite P are the caller's to ensure).
template <class T>
inline const char* adi_step_check(GridViewT<T> g, const AdiBoundaryT<T>& bc,
                                  const AdiStepParamsT<T>& prm, T dt) {
  if (!g.P || !g.porosity || !g.permeability) return "grid needs P, porosity and permeability";
  if (g.nx < 2 || g.ny < 2 || !(g.dx > T(0))) return "grid needs >= 2 x 2 nodes and dx > 0";
  if (!bc.fixed) return "boundary needs the per-node fixed codes";
  if (!(prm.mu > T(0)) || !(prm.beta > T(0))) return "mu and beta must be positive";
  if (prm.slots < 1) return "slots must be >= 1";
  if (!(dt > T(0))) return "dt must be positive";
  return nullptr;
}

// Advances g.P from t to t + dt. On entry the held nodes of g.P must hold their values at
// t (adi_set_held(bc, values_at_t, ...)); coefficients are lagged at t (eq. 9 frozen over
// the step). Writes g.P and the scratch only. Same bits on any space and thread count.
template <int Wx = adi_width_x, int Wy = adi_width_y, class Space, class T>
void adi_step(Space space, GridViewT<T> g, const AdiBoundaryT<T>& bc,
              const AdiStepParamsT<T>& prm, T dt, AdiStepScratchT<T> scr) {
  PressureCoeffParams<T> cp;
  cp.mu = prm.mu;
  cp.beta = prm.beta;
  cp.node_k = prm.node_k;
  cp.solid_velocity = prm.solid_velocity;
  const PressureCoeffViewT<T> c{scr.t_x, scr.t_y, scr.rc, scr.src, bc.fixed, g.nx, g.ny,
                                prm.node_k};
  const bool pr = prm.method == AdiMethod::peaceman_rachford;
  const T h = pr ? T(0.5) * dt : dt;
  auto sx = adi_sweep_x(c, static_cast<const T*>(g.P), scr.p_star);
  adi_set_held(bc, pr ? bc.half : bc.end, g.nx, g.ny, scr.p_star);
  sx.h = h; sx.theta = pr ? T(1) : T(0); sx.hs = h;
  adi_coefficients_and_x_half_step<Wx>(space, g, cp, bc.injection, c, sx, scr.lines, prm.slots);
  auto sy = adi_sweep_y(c, static_cast<const T*>(scr.p_star), g.P);
  adi_set_held(bc, bc.end, g.nx, g.ny, g.P);
  sy.h = h; sy.theta = pr ? T(1) : T(0); sy.hs = pr ? h : T(0);
  adi_half_step<Wy>(space, sy, scr.lines, prm.slots);
}

}  // namespace hf
