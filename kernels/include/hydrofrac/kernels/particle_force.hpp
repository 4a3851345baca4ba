// The net force on one lattice particle (SPEC.md section 2): linear central springs (eq. 15
// with eq. 1 stiffness), repulsion of broken pairs under compression, elastic walls (eq. 3), a
// constant body force and its external force. The pieces every force kernel shares.
#pragma once
#include <cmath>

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

// Tension / length of a spring of length len [N/m^2] (> 0 in tension, repulsion of broken
// pairs included; 0 for coincident ends): the force on either end is this times the vector
// to the other end.
template <class T>
inline T spring_scale(T len, T rest, T k, bool broken) {
  const T f = bond_tension(len, rest, k, broken);
  return len > T(0) ? f / len : T(0);
}
// spring_scale of bond e at the particles' stored positions. With its ends given, q and o
// either way round (the same bits: a difference only changes sign), b.i and b.j are not read.
template <class T>
inline T bond_scale(ParticleViewT<T> p, BondViewT<T> b, index_t e, index_t q, index_t o) {
  const T dx = p.x[o] - p.x[q], dy = p.y[o] - p.y[q];
  return spring_scale(std::sqrt(dx * dx + dy * dy), b.rest[e], b.k[e], b.broken[e] != 0);
}
template <class T>
inline T bond_scale(ParticleViewT<T> p, BondViewT<T> b, index_t e) {
  return bond_scale(p, b, e, b.i[e], b.j[e]);
}

// Tension over strength of bond e (> 1: over it; compressive springs <= 0), 0 if it is
// broken: what the breaking step compares with 1.
template <class T>
inline T bond_strength_ratio_at(ParticleViewT<T> p, BondViewT<T> b, index_t e) {
  if (b.broken[e]) return T(0);
  const index_t i = b.i[e], j = b.j[e];
  const T dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
  const T len = std::sqrt(dx * dx + dy * dy);
  return b.k[e] * (len - b.rest[e]) / b.strength[e];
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

// The end of every particle's force: walls, body force and external force on particle q at
// (xq, yq), added to its spring sums fx, fy (ks: the stiffness of the springs acting), in
// this order; kx, ky also count the wall contacts.
template <class T>
inline ParticleForce<T> finish_particle_force(ParticleViewT<T> p, const WallsT<T>& w,
                                              BodyForceT<T> g, index_t q, T xq, T yq, T fx,
                                              T fy, T ks) {
  T kx = ks, ky = ks;
  add_wall_force(w, xq, yq, p.radius[q], fx, fy, kx, ky);
  fx += g.fx;
  fy += g.fy;
  if (p.fext_x) fx += p.fext_x[q];
  if (p.fext_y) fy += p.fext_y[q];
  return {fx, fy, kx, ky};
}

// Net force on particle q at position (xq, yq) (others at their stored positions):
// springs + walls + body force + external force. Used by the force pass and by SOR. `bonds`:
// the IncidenceView, or on a perfect lattice its LatticeStencil (for_each_bond, views.hpp).
template <class T, class Bonds>
inline ParticleForce<T> particle_force_at(ParticleViewT<T> p, BondViewT<T> b, Bonds bonds,
                                          WallsT<T> w, BodyForceT<T> g, index_t q, T xq, T yq) {
  T fx = 0, fy = 0, ks = 0;
  for_each_bond(b, bonds, q, [&](index_t e, index_t o) {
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
  });
  return finish_particle_force(p, w, g, q, xq, yq, fx, fy, ks);
}

}  // namespace hf
