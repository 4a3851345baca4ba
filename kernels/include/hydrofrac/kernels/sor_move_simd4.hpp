// sor_move (sor_step.hpp) for a vector of members at a time (simd4.hpp, four or eight
// lanes): the local equilibrium step omega F / k on each axis and the cap at a fraction of the
// radius, per lane the same operations in the same order as sor_move: the same bits.
// Shared by the sor sweep on the perfect lattice (sor_stencil_simd4.hpp) and on any bond
// list (csr_force_simd4.hpp).
#pragma once
#include "hydrofrac/kernels/particle_force.hpp"
#include "hydrofrac/kernels/simd4.hpp"
#include "hydrofrac/kernels/views.hpp"

#if HF_SIMD4
namespace hf::simd4 {

// A vector of members at (xq, yq) with radii r under net forces (fx, fy) and stiffness sums
// (kx, ky), as sor_move takes them: sets their steps (dx, dy) and the steps' lengths len, capped at
// cap_fraction r. Returns the lanes in which sor_move takes another branch, whose dx, dy and
// len are not its: no spring or contact acting on an axis (free flight), or a step that would
// carry the member into a wall it does not touch yet (sor_axis_step's stop at the surface).
template <class D>
[[gnu::always_inline]] inline mask_of<D> sor_move_lanes(D fx, D fy, D kx, D ky, D xq, D yq, D r,
                                                        const WallsT<double>& w, double omega,
                                                        double cap_fraction, D& dx, D& dy,
                                                        D& len) {
  mask_of<D> other = ~((kx > D{}) & (ky > D{}));
  const D om = splat_as<D>(omega);
  dx = om * fx / kx;  // sor_axis_step without a wall in reach
  dy = om * fy / ky;
  if (w.active) {
    auto into = [&](unsigned lo_bit, double lo_wall, unsigned hi_bit, double hi_wall, D c, D d)
                    __attribute__((always_inline)) {
      if (w.active & hi_bit) {
        const D gap = splat_as<D>(hi_wall) - (c + r);
        other |= (d > D{}) & (gap >= D{}) & (d > gap);
      }
      if (w.active & lo_bit) {
        const D gap = (c - r) - splat_as<D>(lo_wall);
        other |= (d < D{}) & (gap >= D{}) & (-d > gap);
      }
    };
    into(wall_left, w.left, wall_right, w.right, xq, dx);
    into(wall_bottom, w.bottom, wall_top, w.top, yq, dy);
  }
  const D cap = splat_as<D>(cap_fraction) * r;
  len = simd4::sqrt(dx * dx + dy * dy);
  const mask_of<D> over = len > cap;
  if (any(over)) {
    const D ratio = cap / len;
    dx = over ? dx * ratio : dx;
    dy = over ? dy * ratio : dy;
    len = over ? cap : len;
  }
  return other;
}

}  // namespace hf::simd4
#endif
