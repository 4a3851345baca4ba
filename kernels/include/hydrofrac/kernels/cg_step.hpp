// The nonlinear conjugate gradients' steps for one particle: the Jacobi preconditioner, z =
// F / diag (diag: the stiffness of the springs acting, plus a touching wall's on its axis, at
// least kmin), zero on fixed particles, with the two products Polak-Ribiere needs; and the
// direction update d <- z + beta d with its max |d| and F . d. precondition and
// update_direction (relax_kernels.hpp) reduce them over the particles; cg_passes_simd4.hpp
// computes them for a vector of particles at a time, the same operations in the same order
// per lane.
#pragma once
#include <cmath>

#include "hydrofrac/kernels/lattice_forces.hpp"
#include "hydrofrac/kernels/particle_force.hpp"
#include "hydrofrac/kernels/views.hpp"

namespace hf {

// The two sums Polak-Ribiere needs from one preconditioner pass: F . z_new and F . z_old.
template <class T>
struct PreconditionDots {
  T new_z = 0, old_z = 0;
};

// The sums joined: as parallel_reduce folds and joins them.
struct PreconditionPlus {
  template <class T>
  constexpr PreconditionDots<T> operator()(PreconditionDots<T> a, PreconditionDots<T> c) const {
    return {a.new_z + c.new_z, a.old_z + c.old_z};
  }
};

// Particle q's new (zx, zy) = F / diag, from its stored force (p.fx, p.fy); returns F . z
// with the new z and with the old one. spring_diag (spring_diagonal's, or null): the sum of
// k over q's springs, -1 where one of them is broken (its springs are then walked: a broken
// one counts only while in contact).
template <class T>
inline PreconditionDots<T> precondition_particle(ParticleViewT<T> p, BondViewT<T> b,
                                                 IncidenceView inc, const WallsT<T>& w, T kmin,
                                                 T* zx, T* zy, const T* spring_diag,
                                                 index_t q) {
  if (p.flags && (p.flags[q] & particle_fixed)) {
    zx[q] = zy[q] = T(0);
    return PreconditionDots<T>{};
  }
  const T old_z = p.fx[q] * zx[q] + p.fy[q] * zy[q];
  const T xq = p.x[q], yq = p.y[q];
  T ks = spring_diag ? spring_diag[q] : T(-1);
  if (ks < T(0)) {
    ks = 0;
    for (index_t c = inc.first[q]; c < inc.first[q + 1]; ++c) {
      const index_t e = inc.bond[c], o = other_end(b, e, q);
      if (!b.broken[e]) {
        ks += b.k[e];
      } else {
        const T dx = p.x[o] - xq, dy = p.y[o] - yq;
        if (dx * dx + dy * dy < b.rest[e] * b.rest[e]) ks += b.k[e];
      }
    }
  }
  T fx = 0, fy = 0, kx = ks, ky = ks;
  add_wall_force(w, xq, yq, p.radius[q], fx, fy, kx, ky);
  zx[q] = p.fx[q] / (kx > kmin ? kx : kmin);
  zy[q] = p.fy[q] / (ky > kmin ? ky : kmin);
  return PreconditionDots<T>{p.fx[q] * zx[q] + p.fy[q] * zy[q], old_z};
}

// Particle q's d <- z + beta d; returns max(|dx|, |dy|) and F . d (0 if it is fixed).
template <class T>
inline MaxDot<T> update_direction_at(ParticleViewT<T> p, const T* zx, const T* zy, T beta,
                                     T* dx, T* dy, index_t q) {
  dx[q] = zx[q] + beta * dx[q];
  dy[q] = zy[q] + beta * dy[q];
  const T ax = std::fabs(dx[q]), ay = std::fabs(dy[q]);
  const bool fixed = p.flags && (p.flags[q] & particle_fixed);
  return MaxDot<T>{ax < ay ? ay : ax, fixed ? T(0) : p.fx[q] * dx[q] + p.fy[q] * dy[q]};
}

}  // namespace hf
