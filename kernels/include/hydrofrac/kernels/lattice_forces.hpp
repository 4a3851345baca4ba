// Net force on lattice particles (SPEC.md section 2): linear central springs (eq. 15 with
// eq. 1 stiffness), repulsion of broken pairs under compression, elastic walls (eq. 3),
// a constant body force (gravity with buoyancy) and per-particle external forces.
// Owner-computes: each particle gathers over its own bonds in CSR order, so the result is
// the same bits on any thread count. Forces are per unit thickness [N/m], > 0 along +x/+y.
#pragma once
#include <cmath>

#include "hydrofrac/exec/parallel.hpp"
#include "hydrofrac/kernels/views.hpp"

namespace hf {

// The four elastic walls of the box (eq. 3). A wall acts only if its `active` bit is set:
// bit 0 left (x = left, normal +x into the box), bit 1 right, bit 2 bottom, bit 3 top.
// A particle of radius r overlapping a wall by d > 0 gets the force k_w * d along the
// inward normal.
template <class T>
struct WallsT {
  T left = 0, right = 0, bottom = 0, top = 0;  // wall positions [m]
  T k = 0;                                      // wall stiffness k_w [N/m]
  unsigned active = 0;                          // bit set: 1 left, 2 right, 4 bottom, 8 top
};
using Walls = WallsT<real>;

enum WallBit : unsigned { wall_left = 1u, wall_right = 2u, wall_bottom = 4u, wall_top = 8u };

// Constant force added to every particle (gravity with buoyancy, eq. 17-20: (0, -rho_eff g A l)).
template <class T>
struct BodyForceT {
  T fx = 0, fy = 0;  // [N/m]
};
using BodyForce = BodyForceT<real>;

// Force and diagonal stiffness sums on one particle.
template <class T>
struct ParticleForce {
  T fx, fy;  // net force [N/m]
  T kx, ky;  // sum of the stiffnesses of the active springs (both) plus the wall contacts
             // acting along x (kx) or y (ky) [N/m]
};

// Spring force magnitude of bond e between particles q (this end) and o at separation
// (dx, dy) = x_o - x_q, length len: > 0 in tension. Broken bonds only repel (len < L0).
template <class T>
inline T bond_tension(T len, T rest, T k, bool broken) {
  const T stretch = len - rest;
  return (!broken || stretch < T(0)) ? k * stretch : T(0);
}

// Wall force on one particle at (x, y) with radius r (eq. 3); adds to (fx, fy) and to the
// stiffness sums along x (kx) and y (ky).
template <class T>
inline void add_wall_force(const WallsT<T>& w, T x, T y, T r, T& fx, T& fy, T& kx, T& ky) {
  if (w.active & wall_left) {
    const T d = w.left - (x - r);
    if (d > T(0)) { fx += w.k * d; kx += w.k; }
  }
  if (w.active & wall_right) {
    const T d = (x + r) - w.right;
    if (d > T(0)) { fx -= w.k * d; kx += w.k; }
  }
  if (w.active & wall_bottom) {
    const T d = w.bottom - (y - r);
    if (d > T(0)) { fy += w.k * d; ky += w.k; }
  }
  if (w.active & wall_top) {
    const T d = (y + r) - w.top;
    if (d > T(0)) { fy -= w.k * d; ky += w.k; }
  }
}

// Net force on particle q at position (xq, yq) (others at their stored positions):
// springs + walls + body force + external force. Used by the force pass and by SOR.
template <class T>
inline ParticleForce<T> particle_force_at(ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc,
                                          WallsT<T> w, BodyForceT<T> g, index_t q, T xq, T yq) {
  T fx = 0, fy = 0, ks = 0;
  for (index_t c = inc.first[q]; c < inc.first[q + 1]; ++c) {
    const index_t e = inc.bond[c], o = other_end(b, e, q);
    const T dx = p.x[o] - xq, dy = p.y[o] - yq;
    const T len = std::sqrt(dx * dx + dy * dy);
    const bool broken = b.broken[e] != 0;
    const T f = bond_tension(len, b.rest[e], b.k[e], broken);
    if (!broken || len < b.rest[e]) ks += b.k[e];
    if (len > T(0)) {
      const T s = f / len;  // tension pulls q towards o
      fx += s * dx;
      fy += s * dy;
    }
  }
  T kx = ks, ky = ks;
  add_wall_force(w, xq, yq, p.radius[q], fx, fy, kx, ky);
  fx += g.fx;
  fy += g.fy;
  if (p.fext_x) fx += p.fext_x[q];
  if (p.fext_y) fy += p.fext_y[q];
  return {fx, fy, kx, ky};
}

// p.fx, p.fy <- net force on every particle (fixed ones included; callers mask them).
template <class Space, class T>
void lattice_forces(Space s, ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc, WallsT<T> w,
                    BodyForceT<T> g) {
  parallel_for(s, p.n, [=](index_t q) {
    const ParticleForce<T> f = particle_force_at(p, b, inc, w, g, q, p.x[q], p.y[q]);
    p.fx[q] = f.fx;
    p.fy[q] = f.fy;
  });
}

// Tension / length of a spring of length len [N/m^2] (> 0 in tension, repulsion of broken
// pairs included; 0 for coincident ends): the force on either end is this times the vector
// to the other end.
template <class T>
inline T spring_scale(T len, T rest, T k, bool broken) {
  const T f = bond_tension(len, rest, k, broken);
  return len > T(0) ? f / len : T(0);
}
// spring_scale of bond e at the particles' stored positions.
template <class T>
inline T bond_scale(ParticleViewT<T> p, BondViewT<T> b, index_t e) {
  const index_t i = b.i[e], j = b.j[e];
  const T dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
  return spring_scale(std::sqrt(dx * dx + dy * dy), b.rest[e], b.k[e], b.broken[e] != 0);
}

// Per-bond pass of the two-pass form: scale[e] = bond_scale(e). One value per bond: the
// costly square root is taken once per bond, and the gather rebuilds the direction from
// cached positions.
template <class Space, class T>
void bond_forces(Space s, ParticleViewT<T> p, BondViewT<T> b, T* scale) {
  parallel_for(s, b.n, [=](index_t e) { scale[e] = bond_scale(p, b, e); });
}

// Walls, body force and external force on particle q at (xq, yq), added to its spring sum
// (fx, fy): the end of every force gather.
template <class T>
inline void add_nonspring_forces(ParticleViewT<T> p, const WallsT<T>& w, BodyForceT<T> g,
                                 index_t q, T xq, T yq, T& fx, T& fy) {
  T kx = 0, ky = 0;
  add_wall_force(w, xq, yq, p.radius[q], fx, fy, kx, ky);
  fx += g.fx;
  fy += g.fy;
  if (p.fext_x) fx += p.fext_x[q];
  if (p.fext_y) fy += p.fext_y[q];
}

// The gather for particle q with scale_of(e) giving bond e's tension / length (the stored
// scale[e] of pass 1, or bond_scale computed on the spot: the same bits).
template <class T, class ScaleOf>
inline void gather_particle_force_with(ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc,
                                       ScaleOf scale_of, const WallsT<T>& w, BodyForceT<T> g,
                                       index_t q) {
  T fx = 0, fy = 0;
  const T xq = p.x[q], yq = p.y[q];
  for (index_t c = inc.first[q]; c < inc.first[q + 1]; ++c) {
    const index_t e = inc.bond[c], o = other_end(b, e, q);
    const T sc = scale_of(e);
    fx += sc * (p.x[o] - xq);
    fy += sc * (p.y[o] - yq);
  }
  add_nonspring_forces(p, w, g, q, xq, yq, fx, fy);
  p.fx[q] = fx;
  p.fy[q] = fy;
}

// Second pass for particle q: p.fx, p.fy <- sum over its bonds (fixed CSR order) of
// scale[e] (x_other - x_q), + walls + body force + external force. The two ends of a bond
// get exactly opposite forces (the difference of positions is antisymmetric).
template <class T>
inline void gather_particle_force(ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc,
                                  const T* scale, const WallsT<T>& w, BodyForceT<T> g,
                                  index_t q) {
  gather_particle_force_with(p, b, inc, [scale](index_t e) { return scale[e]; }, w, g, q);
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
// (> 1: over strength), 0 for broken ones. Compressive springs have ratio <= 0.
template <class Space, class T>
void bond_strength_ratio(Space s, ParticleViewT<T> p, BondViewT<T> b, T* ratio) {
  parallel_for(s, b.n, [=](index_t e) {
    if (b.broken[e]) { ratio[e] = T(0); return; }
    const index_t i = b.i[e], j = b.j[e];
    const T dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    const T len = std::sqrt(dx * dx + dy * dy);
    ratio[e] = b.k[e] * (len - b.rest[e]) / b.strength[e];
  });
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
