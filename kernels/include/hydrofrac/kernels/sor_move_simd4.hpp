// sor_move (sor_step.hpp) for four members at a time, in four-lane double vectors
// (simd4.hpp): the local equilibrium step omega F / k on each axis and the cap at a fraction
// of the radius, per lane the same operations in the same order as sor_move: the same bits.
// Shared by the sor sweep on the perfect lattice (sor_stencil_simd4.hpp) and on any bond
// list (csr_force_simd4.hpp).
#pragma once
#include "hydrofrac/kernels/particle_force.hpp"
#include "hydrofrac/kernels/simd4.hpp"
#include "hydrofrac/kernels/views.hpp"

#if HF_SIMD4
namespace hf::simd4 {

// Four members at (xq, yq) with radii r under net forces (fx, fy) and stiffness sums (kx, ky),
// as sor_move takes them: sets their steps (dx, dy) and the steps' lengths len, capped at
// cap_fraction r. Returns the lanes in which sor_move takes another branch, whose dx, dy and
// len are not its: no spring or contact acting on an axis (free flight), or a step that would
// carry the member into a wall it does not touch yet (sor_axis_step's stop at the surface).
[[gnu::always_inline]] inline m4 sor_move4(d4 fx, d4 fy, d4 kx, d4 ky, d4 xq, d4 yq, d4 r,
                                           const WallsT<double>& w, double omega,
                                           double cap_fraction, d4& dx, d4& dy, d4& len) {
  m4 other = ~((kx > d4{}) & (ky > d4{}));
  const d4 om = splat(omega);
  dx = om * fx / kx;  // sor_axis_step without a wall in reach
  dy = om * fy / ky;
  if (w.active) {
    auto into = [&](unsigned lo_bit, double lo_wall, unsigned hi_bit, double hi_wall, d4 c,
                    d4 d) __attribute__((always_inline)) {
      if (w.active & hi_bit) {
        const d4 gap = splat(hi_wall) - (c + r);
        other |= (d > d4{}) & (gap >= d4{}) & (d > gap);
      }
      if (w.active & lo_bit) {
        const d4 gap = (c - r) - splat(lo_wall);
        other |= (d < d4{}) & (gap >= d4{}) & (-d > gap);
      }
    };
    into(wall_left, w.left, wall_right, w.right, xq, dx);
    into(wall_bottom, w.bottom, wall_top, w.top, yq, dy);
  }
  const d4 cap = splat(cap_fraction) * r;
  len = simd4::sqrt(dx * dx + dy * dy);
  const m4 over = len > cap;
  if (any(over)) {
    const d4 ratio = cap / len;
    dx = over ? dx * ratio : dx;
    dy = over ? dy * ratio : dy;
    len = over ? cap : len;
  }
  return other;
}

}  // namespace hf::simd4
#endif
