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
#include "hydrofrac/kernels/cg_passes_simd4.hpp"
#include "hydrofrac/kernels/cg_step.hpp"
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
#if HF_SIMD4
  if constexpr (std::is_same_v<T, double>)
    return parallel_reduce_blocks(
        s, p.n,
        [=](index_t lo, index_t hi) {
          return simd4::precondition_range<simd4::widest_lanes>(p, b, inc, w, kmin, zx, zy,
                                                                spring_diag, lo, hi);
        },
        PreconditionDots<T>{}, PreconditionPlus{});
#endif
  return parallel_reduce(
      s, p.n,
      [=](index_t q) {
        return precondition_particle(p, b, inc, w, kmin, zx, zy, spring_diag, q);
      },
      PreconditionDots<T>{}, PreconditionPlus{});
}

// d <- z + beta d (zero on fixed particles, as z is). Returns max |d component| and F . d
// over free particles with the stored forces.
template <class Space, class T>
MaxDot<T> update_direction(Space s, ParticleViewT<T> p, const T* zx, const T* zy, T beta,
                           T* dx, T* dy) {
#if HF_SIMD4
  if constexpr (std::is_same_v<T, double>)
    return parallel_reduce_blocks(
        s, p.n,
        [=](index_t lo, index_t hi) {
          return simd4::update_direction_range<simd4::widest_lanes>(p, zx, zy, beta, dx, dy, lo,
                                                                    hi);
        },
        MaxDot<T>{}, MaxDotJoin{});
#endif
  return parallel_reduce(
      s, p.n, [=](index_t q) { return update_direction_at(p, zx, zy, beta, dx, dy, q); },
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
