// The net force of four particles at a time over any bond list (CSR incidences), in explicit
// four-lane double vectors (simd4.hpp): lane l walks particle l's own bonds in CSR order, as
// particle_force_at does, the bonds' data and the other ends' positions loaded lane by lane.
// The square roots and divisions, which hold the scalar gather, then run four at a time. Per
// lane the same operations in the same order as particle_force_at: the same bits. Used by
// lattice_forces (four consecutive particles) and by the sor colour sweep off the perfect
// lattice (four members of a colour class, which share no bond, so the scalar order's moves
// of the earlier ones do not change the later ones' forces).
#pragma once
#include "hydrofrac/exec/parallel.hpp"
#include "hydrofrac/kernels/particle_force.hpp"
#include "hydrofrac/kernels/simd4.hpp"
#include "hydrofrac/kernels/sor_move_simd4.hpp"
#include "hydrofrac/kernels/sor_step.hpp"
#include "hydrofrac/kernels/views.hpp"
#include "hydrofrac/kernels/wall_force_simd4.hpp"

#if HF_SIMD4
#include <algorithm>

namespace hf::simd4 {

// Four particles' net force (fx, fy) and stiffness sums (kx, ky: the springs acting plus the
// wall contacts on that axis): ParticleForce in lanes.
struct Force4 {
  d4 fx{}, fy{}, kx{}, ky{};
};

// bond(e, o, active) for the incidences of the four particles q[0 .. 3] in CSR order, the
// t-th call for each lane's t-th bond e[l] to its other end o[l]; `active`: the lanes that
// have one (the others pass bond 0 with themselves as the other end, so dx = dy = 0 there).
template <class F>
[[gnu::always_inline]] inline void for_incidences4(const BondViewT<double>& b, IncidenceView inc,
                                                   const index_t (&q)[4], F&& bond) {
  index_t c0[4], deg[4];
#pragma GCC unroll 4
  for (int l = 0; l < 4; ++l) {
    c0[l] = opaque(inc.first[q[l]]);
    deg[l] = opaque(inc.first[q[l] + 1]) - c0[l];
  }
  const index_t dmin = std::min(std::min(deg[0], deg[1]), std::min(deg[2], deg[3]));
  const index_t dmax = std::max(std::max(deg[0], deg[1]), std::max(deg[2], deg[3]));
  constexpr int dcap = 8;  // the incidences whose ends are read ahead of the arithmetic
  if (dmin == dmax && dmax <= dcap) {
    // all ends first, so that their loads do not wait behind the arithmetic
    index_t e[dcap][4], o[dcap][4];
    for (index_t t = 0; t < dmax; ++t)
#pragma GCC unroll 4
      for (int l = 0; l < 4; ++l) {
        e[t][l] = opaque(inc.bond[c0[l] + t]);
        o[t][l] = opaque(other_end(b, e[t][l], q[l]));
      }
    for (index_t t = 0; t < dmax; ++t) bond(e[t], o[t], ~m4{});
  } else {
    for (index_t t = 0; t < dmax; ++t) {
      index_t e[4], o[4];
      m4 active;
#pragma GCC unroll 4
      for (int l = 0; l < 4; ++l) {
        const bool has = t < deg[l];
        e[l] = has ? opaque(inc.bond[c0[l] + t]) : 0;
        o[l] = has ? opaque(other_end(b, e[l], q[l])) : q[l];
        active[l] = has ? -1 : 0;
      }
      bond(e, o, active);
    }
  }
}

// Lanes of the bonds e[0 .. 3] whose broken flag is set (none: all zero).
[[gnu::always_inline]] inline m4 broken_lanes(const BondViewT<double>& b, const index_t (&e)[4]) {
  return m4{b.broken[e[0]] ? -1 : 0, b.broken[e[1]] ? -1 : 0, b.broken[e[2]] ? -1 : 0,
            b.broken[e[3]] ? -1 : 0};
}

// particle_force_at for the four particles q[0 .. 3] at (xq, yq) (xq[l] = p.x[q[l]]), whose
// radii are r, and external forces ex, ey (zero when p has none).
[[gnu::always_inline]] inline Force4 csr_force4(const ParticleViewT<double>& p,
                                                const BondViewT<double>& b, IncidenceView inc,
                                                const WallsT<double>& w, BodyForceT<double> g,
                                                const index_t (&q)[4], d4 xq, d4 yq, d4 r,
                                                d4 ex, d4 ey) {
  d4 fx{}, fy{}, ks{};
  // (inactive lanes: dx = dy = 0, so only ks needs the mask)
  for_incidences4(b, inc, q, [&](const index_t (&e)[4], const index_t (&o)[4], m4 active)
                                 __attribute__((always_inline)) {
    const d4 dx = load_lanes(p.x, o) - xq, dy = load_lanes(p.y, o) - yq;
    const d4 rest = load_lanes(b.rest, e), k = load_lanes(b.k, e);
    const d4 len = simd4::sqrt(dx * dx + dy * dy);
    const d4 stretch = len - rest;
    d4 f = k * stretch;  // bond_tension
    m4 acting = active;
    if (b.broken[e[0]] | b.broken[e[1]] | b.broken[e[2]] | b.broken[e[3]]) {
      const m4 broken = broken_lanes(b, e);
      f = (broken & ~(stretch < d4{})) ? d4{} : f;
      acting &= ~broken | (len < rest);
    }
    ks = acting ? ks + k : ks;
    const m4 apart = len > d4{};
    const d4 sc = f / len;
    fx = apart ? fx + sc * dx : fx;
    fy = apart ? fy + sc * dy : fy;
  });
  // finish_particle_force in lanes
  Force4 out{fx, fy, ks, ks};
  if (w.active) add_wall_force_lanes(w, xq, yq, r, out.fx, out.fy, &out.kx, &out.ky);
  out.fx += splat_as<d4>(g.fx);
  out.fy += splat_as<d4>(g.fy);
  if (p.fext_x) out.fx += ex;
  if (p.fext_y) out.fy += ey;
  return out;
}

// lattice_forces on particles lo .. hi - 1: p.fx, p.fy <- their net force.
inline void csr_forces_range(ParticleViewT<double> p, BondViewT<double> b, IncidenceView inc,
                             const WallsT<double>& w, BodyForceT<double> g, index_t lo,
                             index_t hi) {
  index_t q = lo;
  for (; q + 4 <= hi; q += 4) {
    const index_t qs[4] = {q, q + 1, q + 2, q + 3};
    const Force4 f = csr_force4(p, b, inc, w, g, qs, load(p.x + q), load(p.y + q),
                                load(p.radius + q), p.fext_x ? load(p.fext_x + q) : d4{},
                                p.fext_y ? load(p.fext_y + q) : d4{});
    store(p.fx + q, f.fx);
    store(p.fy + q, f.fy);
  }
  for (; q < hi; ++q) {
    const ParticleForce<double> f = particle_force_at(p, b, inc, w, g, q, p.x[q], p.y[q]);
    p.fx[q] = f.fx;
    p.fy[q] = f.fy;
  }
}

// sor_member_step on members[lo .. hi) of one colour class, in order, four members' forces
// and moves at a time (a lane in which sor_move takes a branch the lanes do not, free flight
// or a stop at a wall, calls sor_move itself); returns their move lengths folded left from
// the first (parallel_reduce's fold).
inline double sor_csr_members(ParticleViewT<double> p, BondViewT<double> b, IncidenceView inc,
                              const WallsT<double>& w, BodyForceT<double> g,
                              const index_t* members, index_t lo, index_t hi, double omega,
                              double cap_fraction) {
  if (lo >= hi) return 0;
  double acc = sor_member_step(p, b, inc, w, g, members[lo], omega, cap_fraction);
  index_t m = lo + 1;
  for (; m + 4 <= hi; m += 4) {
    const index_t q[4] = {opaque(members[m]), opaque(members[m + 1]), opaque(members[m + 2]),
                          opaque(members[m + 3])};
    auto lanes = [&](const double* v) { return v ? load_lanes(v, q) : d4{}; };
    const d4 xq = lanes(p.x), yq = lanes(p.y), r = lanes(p.radius);
    const Force4 f = csr_force4(p, b, inc, w, g, q, xq, yq, r, lanes(p.fext_x), lanes(p.fext_y));
    d4 dx, dy, len;
    const m4 other =
        sor_move_lanes(f.fx, f.fy, f.kx, f.ky, xq, yq, r, w, omega, cap_fraction, dx, dy, len);
    for (int l = 0; l < 4; ++l) {
      double moved = 0;  // fixed members stay
      if (!(p.flags && (p.flags[q[l]] & particle_fixed))) {
        if (other[l]) {
          moved = sor_move(p, w, q[l], ParticleForce<double>{f.fx[l], f.fy[l], f.kx[l], f.ky[l]},
                           omega, cap_fraction);
        } else {
          p.x[q[l]] = xq[l] + dx[l];
          p.y[q[l]] = yq[l] + dy[l];
          moved = len[l];
        }
      }
      acc = MaxJoin{}(acc, moved);
    }
  }
  for (; m < hi; ++m)
    acc = MaxJoin{}(acc, sor_member_step(p, b, inc, w, g, members[m], omega, cap_fraction));
  return acc;
}

}  // namespace hf::simd4
#endif
