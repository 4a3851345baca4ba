// Kernels of the lattice relaxation schemes (SPEC.md section 2, "Relaxation"):
//  - sor_colour_sweep: the original code's local equilibrium move dx = omega * sum F / sum k,
//    capped at a fraction of the radius, over one colour class of the bond graph (no two
//    particles of a class share a bond, so the class updates in parallel = Gauss-Seidel);
//  - vector operations of the preconditioned nonlinear conjugate gradients.
// Fixed particles (particle_fixed) never move. All reductions are deterministic.
#pragma once
#include <cmath>
#include <type_traits>

#include "hydrofrac/exec/parallel.hpp"
#include "hydrofrac/kernels/csr_force_simd4.hpp"
#include "hydrofrac/kernels/sor_step.hpp"
#include "hydrofrac/kernels/sor_stencil_simd4.hpp"
#include "hydrofrac/kernels/views.hpp"

namespace hf {

// One Gauss-Seidel pass over the `count` particles members[0..count) (sor_member_step on
// each). Returns the largest displacement length [m]. On a perfect lattice (inc.lattice.nx
// > 0) each member's bonds come from the lattice's offsets (for_each_bond), and in double
// where the target has AVX, runs of members three columns apart in a bulk row (a colour class
// of the triangular lattice's 3-colouring) move in vectors of `lanes` lanes
// (sor_stencil_simd4.hpp; lanes = 1: member by member); on any other bond list four members'
// forces are taken at a time (csr_force_simd4.hpp): the same bits.
template <int lanes = simd4::sor_lanes, class Space, class T>
T sor_colour_sweep(Space s, ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc, WallsT<T> w,
                   BodyForceT<T> g, const index_t* members, index_t count, T omega, T cap_fraction) {
#if HF_SIMD4
  if constexpr (std::is_same_v<T, double> && lanes > 1) {
    if (inc.lattice.nx > 0)
      return parallel_reduce_blocks(
          s, count,
          [=](index_t lo, index_t hi) {
            return simd4::sor_stencil_members<lanes>(p, b, inc, w, g, members, lo, hi, omega,
                                                     cap_fraction);
          },
          T(0), MaxJoin{});
    return parallel_reduce_blocks(
        s, count,
        [=](index_t lo, index_t hi) {
          return simd4::sor_csr_members(p, b, inc, w, g, members, lo, hi, omega, cap_fraction);
        },
        T(0), MaxJoin{});
  }
#endif
  auto sweep = [&](auto bonds) {
    return parallel_reduce(
        s, count,
        [=](index_t m) {
          return sor_member_step(p, b, bonds, w, g, members[m], omega, cap_fraction);
        },
        T(0), MaxJoin{});
  };
  if (inc.lattice.nx > 0) return sweep(inc.lattice);
  return sweep(inc);
}

// The two sums Polak-Ribiere needs from one preconditioner pass: F . z_new and F . z_old.
template <class T>
struct PreconditionDots {
  T new_z = 0, old_z = 0;
};

// The spring part of the Jacobi diagonal, for precondition: diag[q] = the sum of k over q's
// bonds (in its CSR order) when none of them is broken, else -1 (a broken bond counts only
// while it is in contact, so precondition walks that particle's bonds every time). Valid
// while the bonds' k and broken flags stay as they are (one relaxation).
template <class Space, class T>
void spring_diagonal(Space s, BondViewT<T> b, IncidenceView inc, T* diag) {
  parallel_for(s, inc.n, [=](index_t q) {
    T ks = 0;
    bool intact = true;
    for (index_t c = inc.first[q]; c < inc.first[q + 1]; ++c) {
      const index_t e = inc.bond[c];
      intact = intact && !b.broken[e];
      ks += b.k[e];
    }
    diag[q] = intact ? ks : T(-1);
  });
}

// Jacobi-preconditioned direction for CG: (zx, zy) = F / diag, zero on fixed particles.
// diag is the particle's sum of active spring stiffnesses plus its wall contacts on that
// axis (floored at kmin). Returns sum F.z of the new z and, read before it is overwritten,
// sum F.z of the old one (both over free particles). spring_diag (spring_diagonal's, or
// null) saves walking the bonds of every particle without a broken one: the same bits.
template <class Space, class T>
PreconditionDots<T> precondition(Space s, ParticleViewT<T> p, BondViewT<T> b,
                                 IncidenceView inc, WallsT<T> w, T kmin, T* zx, T* zy,
                                 const T* spring_diag = nullptr) {
  struct Plus {
    constexpr PreconditionDots<T> operator()(PreconditionDots<T> a, PreconditionDots<T> c) const {
      return {a.new_z + c.new_z, a.old_z + c.old_z};
    }
  };
  return parallel_reduce(
      s, p.n,
      [=](index_t q) {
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
      },
      PreconditionDots<T>{}, Plus{});
}

// d <- z + beta d (zero on fixed particles, as z is). Returns max |d component| and F . d
// over free particles with the stored forces.
template <class Space, class T>
MaxDot<T> update_direction(Space s, ParticleViewT<T> p, const T* zx, const T* zy, T beta,
                           T* dx, T* dy) {
  return parallel_reduce(
      s, p.n,
      [=](index_t q) {
        dx[q] = zx[q] + beta * dx[q];
        dy[q] = zy[q] + beta * dy[q];
        const T ax = std::fabs(dx[q]), ay = std::fabs(dy[q]);
        const bool fixed = p.flags && (p.flags[q] & particle_fixed);
        return MaxDot<T>{ax < ay ? ay : ax, fixed ? T(0) : p.fx[q] * dx[q] + p.fy[q] * dy[q]};
      },
      MaxDot<T>{}, MaxDotJoin{});
}

// x <- x + alpha d.
template <class Space, class T>
void move_along(Space s, ParticleViewT<T> p, const T* dx, const T* dy, T alpha) {
  parallel_for(s, p.n, [=](index_t q) {
    p.x[q] += alpha * dx[q];
    p.y[q] += alpha * dy[q];
  });
}

}  // namespace hf
