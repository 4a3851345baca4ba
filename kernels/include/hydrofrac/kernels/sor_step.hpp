// The original code's sor move of one particle (SPEC.md section 2, "Relaxation"): to omega
// times its local equilibrium, dx = omega sum F / sum k, walls taken exactly, capped at a
// fraction of its radius. sor_colour_sweep (relax_kernels.hpp) runs it over a colour class;
// sor_stencil_simd4.hpp runs it four members at a time on the perfect lattice, and
// csr_force_simd4.hpp on any bond list, both moving them by sor_move_simd4.hpp: the same bits.
#pragma once
#include <cmath>

#include "hydrofrac/kernels/particle_force.hpp"
#include "hydrofrac/kernels/views.hpp"

namespace hf {

// Local move along one axis: omega F / k, except that a step carrying a free particle into
// a wall it does not touch yet stops at the wall surface and continues with the wall's
// stiffness added (the exact local equilibrium of the piecewise-linear contact), so a stiff
// wall cannot throw the sweep out (energy would rise by k_w d^2 / 2).
template <class T>
inline T sor_axis_step(T f, T k, T omega, T kw, T lo_edge, T hi_edge, bool has_lo, T lo_wall,
                       bool has_hi, T hi_wall) {
  T d = omega * f / k;
  if (d > T(0) && has_hi) {
    const T gap = hi_wall - hi_edge;
    if (gap >= T(0) && d > gap) {
      const T rest = f - k * gap;
      d = gap + (rest > T(0) ? omega * rest / (k + kw) : T(0));
    }
  } else if (d < T(0) && has_lo) {
    const T gap = lo_edge - lo_wall;
    if (gap >= T(0) && -d > gap) {
      const T rest = -f - k * gap;
      d = -gap - (rest > T(0) ? omega * rest / (k + kw) : T(0));
    }
  }
  return d;
}

// The sor move of free particle q under its net force f (particle_force_at's) to omega
// times its local equilibrium, dx = omega F_x / (sum k + wall k_w along x), likewise y (the
// original code's sum F / sum k; walls counted on their own axis), capped at cap_fraction of
// its radius. Moves q and returns the length of its move [m].
template <class T>
inline T sor_move(ParticleViewT<T> p, const WallsT<T>& w, index_t q, ParticleForce<T> f,
                  T omega, T cap_fraction) {
  const T cap = cap_fraction * p.radius[q];
  T dx, dy;
  if (f.kx > T(0) && f.ky > T(0)) {
    const T r = p.radius[q];
    dx = sor_axis_step(f.fx, f.kx, omega, w.k, p.x[q] - r, p.x[q] + r,
                       (w.active & wall_left) != 0, w.left, (w.active & wall_right) != 0, w.right);
    dy = sor_axis_step(f.fy, f.ky, omega, w.k, p.y[q] - r, p.y[q] + r,
                       (w.active & wall_bottom) != 0, w.bottom, (w.active & wall_top) != 0, w.top);
  } else {  // no spring or contact: free flight, one capped step along the force
    const T fn = std::sqrt(f.fx * f.fx + f.fy * f.fy);
    dx = fn > T(0) ? cap * f.fx / fn : T(0);
    dy = fn > T(0) ? cap * f.fy / fn : T(0);
  }
  T len = std::sqrt(dx * dx + dy * dy);
  if (len > cap) {
    dx *= cap / len;
    dy *= cap / len;
    len = cap;
  }
  p.x[q] += dx;
  p.y[q] += dy;
  return len;
}

// The sor move of particle q (sor_move under its net force); fixed particles stay. Returns
// the length of its move [m]. `bonds`: as particle_force_at.
template <class T, class Bonds>
inline T sor_member_step(ParticleViewT<T> p, BondViewT<T> b, Bonds bonds, const WallsT<T>& w,
                         BodyForceT<T> g, index_t q, T omega, T cap_fraction) {
  if (p.flags && (p.flags[q] & particle_fixed)) return T(0);
  return sor_move(p, w, q, particle_force_at(p, b, bonds, w, g, q, p.x[q], p.y[q]), omega,
                  cap_fraction);
}

}  // namespace hf
