// Net force on lattice particles (SPEC.md section 2): linear central springs (eq. 15 with
// eq. 1 stiffness), repulsion of broken pairs under compression, elastic walls (eq. 3),
// a constant body force (gravity with buoyancy) and per-particle external forces.
// Owner-computes: each particle gathers over its own bonds in CSR order, so the result is
// the same bits on any thread count. Forces are per unit thickness [N/m], > 0 along +x/+y.
#pragma once
#include <cmath>
#include <type_traits>

#include "hydrofrac/exec/parallel.hpp"
#include "hydrofrac/kernels/bond_lanes_simd4.hpp"
#include "hydrofrac/kernels/csr_force_simd4.hpp"
#include "hydrofrac/kernels/particle_force.hpp"
#include "hydrofrac/kernels/views.hpp"

namespace hf {

// p.fx, p.fy <- net force on every particle (fixed ones included; callers mask them). In
// double where the target has AVX, four particles at a time (csr_force_simd4.hpp): the same
// bits.
template <class Space, class T>
void lattice_forces(Space s, ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc, WallsT<T> w,
                    BodyForceT<T> g) {
#if HF_SIMD4
  if constexpr (std::is_same_v<T, double>) {
    parallel_for_rows(s, Extent2{1, p.n}, 256, [=](index_t lo, index_t hi) {
      simd4::csr_forces_range(p, b, inc, w, g, lo, hi);
    });
    return;
  }
#endif
  parallel_for(s, p.n, [=](index_t q) {
    const ParticleForce<T> f = particle_force_at(p, b, inc, w, g, q, p.x[q], p.y[q]);
    p.fx[q] = f.fx;
    p.fy[q] = f.fy;
  });
}

// Bonds per work item of the per-bond passes (a multiple of every vector width).
inline constexpr index_t bond_pass_rows = 1024;

// Per-bond pass of the two-pass form: scale[e] = bond_scale(e). One value per bond: the
// costly square root is taken once per bond, and the gather rebuilds the direction from
// cached positions. In double where the target has AVX, W bonds at a time
// (bond_lanes_simd4.hpp): the same bits.
template <class Space, class T>
void bond_forces(Space s, ParticleViewT<T> p, BondViewT<T> b, T* scale) {
#if HF_SIMD4
  if constexpr (std::is_same_v<T, double>) {
    parallel_for_rows(s, Extent2{1, b.n}, bond_pass_rows, [=](index_t lo, index_t hi) {
      simd4::bond_scales_range<simd4::widest_lanes>(p, b, scale, lo, hi);
    });
    return;
  }
#endif
  parallel_for(s, b.n, [=](index_t e) { scale[e] = bond_scale(p, b, e); });
}

// Walls, body force and external force on particle q at (xq, yq), added to its spring sum
// (fx, fy): the end of every force gather.
template <class T>
inline void add_nonspring_forces(ParticleViewT<T> p, const WallsT<T>& w, BodyForceT<T> g,
                                 index_t q, T xq, T yq, T& fx, T& fy) {
  const ParticleForce<T> f = finish_particle_force(p, w, g, q, xq, yq, fx, fy, T(0));
  fx = f.fx;
  fy = f.fy;
}

// The gather for particle q with scale_of(e, o) giving bond e's tension / length (o: its
// other end; the stored scale[e] of pass 1, or bond_scale computed on the spot: the same
// bits). `bonds`: as particle_force_at.
template <class T, class Bonds, class ScaleOf>
inline void gather_particle_force_with(ParticleViewT<T> p, BondViewT<T> b, Bonds bonds,
                                       ScaleOf scale_of, const WallsT<T>& w, BodyForceT<T> g,
                                       index_t q) {
  T fx = 0, fy = 0;
  const T xq = p.x[q], yq = p.y[q];
  for_each_bond(b, bonds, q, [&](index_t e, index_t o) {
    const T sc = scale_of(e, o);
    fx += sc * (p.x[o] - xq);
    fy += sc * (p.y[o] - yq);
  });
  add_nonspring_forces(p, w, g, q, xq, yq, fx, fy);
  p.fx[q] = fx;
  p.fy[q] = fy;
}

// The gather for particle q with each bond's scale computed on the spot (bond_scale from q's
// end): what the stencil force takes at the lattice's edges.
template <class T, class Bonds>
inline void gather_particle_force_direct(ParticleViewT<T> p, BondViewT<T> b, Bonds bonds,
                                         const WallsT<T>& w, BodyForceT<T> g, index_t q) {
  gather_particle_force_with(
      p, b, bonds, [=](index_t e, index_t o) { return bond_scale(p, b, e, q, o); }, w, g, q);
}

// Second pass for particle q: p.fx, p.fy <- sum over its bonds (fixed CSR order) of
// scale[e] (x_other - x_q), + walls + body force + external force. The two ends of a bond
// get exactly opposite forces (the difference of positions is antisymmetric).
template <class T>
inline void gather_particle_force(ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc,
                                  const T* scale, const WallsT<T>& w, BodyForceT<T> g,
                                  index_t q) {
  gather_particle_force_with(
      p, b, inc, [scale](index_t e, index_t) { return scale[e]; }, w, g, q);
}

template <class Space, class T>
void gather_bond_forces(Space s, ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc,
                        const T* scale, WallsT<T> w, BodyForceT<T> g) {
  parallel_for(s, p.n, [=](index_t q) { gather_particle_force(p, b, inc, scale, w, g, q); });
}

// A largest component and a dot product over free particles, reduced together.
template <class T>
struct MaxDot {
  T max = 0, dot = 0;
};
struct MaxDotJoin {
  template <class T>
  constexpr MaxDot<T> operator()(MaxDot<T> a, MaxDot<T> c) const {
    return {a.max < c.max ? c.max : a.max, a.dot + c.dot};
  }
};

// max(|fx|, |fy|) of particle q's stored force; 0 if it is fixed.
template <class T>
inline T free_force_max(ParticleViewT<T> p, index_t q) {
  if (p.flags && (p.flags[q] & particle_fixed)) return T(0);
  const T ax = std::fabs(p.fx[q]), ay = std::fabs(p.fy[q]);
  return ax < ay ? ay : ax;
}

// max(|fx|, |fy|) and F . d (0 without d) of particle q's stored force; {0, 0} if it is fixed.
template <class T>
inline MaxDot<T> free_max_dot(ParticleViewT<T> p, const T* dx, const T* dy, index_t q) {
  if (p.flags && (p.flags[q] & particle_fixed)) return MaxDot<T>{};
  return MaxDot<T>{free_force_max(p, q), dx ? p.fx[q] * dx[q] + p.fy[q] * dy[q] : T(0)};
}

// gather_bond_forces fused with max_free_force and F . d on the new forces (d may be null:
// dot = 0): the same values as the separate passes, in one.
template <class Space, class T>
MaxDot<T> gather_bond_forces_max_dot(Space s, ParticleViewT<T> p, BondViewT<T> b,
                                          IncidenceView inc, const T* scale, WallsT<T> w,
                                          BodyForceT<T> g, const T* dx, const T* dy) {
  return parallel_reduce(
      s, p.n,
      [=](index_t q) {
        gather_particle_force(p, b, inc, scale, w, g, q);
        return free_max_dot(p, dx, dy, q);
      },
      MaxDot<T>{}, MaxDotJoin{});
}

// Tension over strength of every bond: ratio[e] = tension / strength for intact bonds
// (> 1: over strength), 0 for broken ones. Compressive springs have ratio <= 0. In vectors
// as bond_forces: the same bits.
template <class Space, class T>
void bond_strength_ratio(Space s, ParticleViewT<T> p, BondViewT<T> b, T* ratio) {
#if HF_SIMD4
  if constexpr (std::is_same_v<T, double>) {
    parallel_for_rows(s, Extent2{1, b.n}, bond_pass_rows, [=](index_t lo, index_t hi) {
      simd4::strength_ratios_range<simd4::widest_lanes>(p, b, ratio, lo, hi);
    });
    return;
  }
#endif
  parallel_for(s, b.n, [=](index_t e) { ratio[e] = bond_strength_ratio_at(p, b, e); });
}

// Largest Cartesian component of the stored net force over free (not fixed) particles [N/m].
template <class Space, class T>
T max_free_force(Space s, ParticleViewT<T> p) {
  return parallel_reduce(
      s, p.n, [=](index_t q) { return free_force_max(p, q); }, T(0), MaxJoin{});
}

// Elastic energy of springs and contacts (broken pairs only in compression) [J/m]:
// sum_bonds 1/2 k (r - L0)^2 + walls 1/2 k_w d^2. Per-bond sum over a deterministic reduce.
template <class Space, class T>
T spring_energy(Space s, ParticleViewT<T> p, BondViewT<T> b) {
  return parallel_reduce(
      s, b.n,
      [=](index_t e) {
        const index_t i = b.i[e], j = b.j[e];
        const T dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
        const T st = std::sqrt(dx * dx + dy * dy) - b.rest[e];
        return (!b.broken[e] || st < T(0)) ? T(0.5) * b.k[e] * st * st : T(0);
      },
      T(0));
}

template <class Space, class T>
T wall_energy(Space s, ParticleViewT<T> p, WallsT<T> w) {
  return parallel_reduce(
      s, p.n,
      [=](index_t q) {
        T fx = 0, fy = 0, kx = 0, ky = 0;
        add_wall_force(w, p.x[q], p.y[q], p.radius[q], fx, fy, kx, ky);
        return T(0.5) * (fx * fx + fy * fy) / (w.k > T(0) ? w.k : T(1));
      },
      T(0));
}

}  // namespace hf
