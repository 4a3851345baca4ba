// The conjugate gradients' per-particle passes in double vectors of W lanes (simd4.hpp):
// the preconditioner (precondition_particle, cg_step.hpp), max |F| and F . d of
// the stored forces (free_max_dot, lattice_forces.hpp) and the direction update
// (update_direction_at, cg_step.hpp). Per lane the same operations in the same order as
// the scalar ones, and the lanes' values folded into the sums one particle after the other
// (InOrderFold), as parallel_reduce folds them: the same bits. The scalar passes spent their
// time in branches, scalar divisions and lane-by-lane work (the preconditioner 2.1 ns per
// particle at 11 500 particles on the Zen 5 VM, 3.8 with walls, as much as the stencil force;
// docs/performance-log.md, 24 December); in lanes the sums' chain of dependent additions
// sets the pace. A vector in which a particle has a broken spring takes
// precondition_particle for each of its particles, as does the ragged end of a range.
#pragma once
#include "hydrofrac/kernels/lattice_forces.hpp"
#include "hydrofrac/kernels/cg_step.hpp"
#include "hydrofrac/kernels/simd4.hpp"
#include "hydrofrac/kernels/wall_force_simd4.hpp"

#if HF_SIMD4
namespace hf::simd4 {

// precondition_particle on particles lo .. hi - 1 in order; returns the sums folded left
// from the first particle's (parallel_reduce's fold).
template <int W>
inline PreconditionDots<double> precondition_range(ParticleViewT<double> p, BondViewT<double> b,
                                                   IncidenceView inc, const WallsT<double>& w,
                                                   double kmin, double* zx, double* zy,
                                                   const double* spring_diag, index_t lo,
                                                   index_t hi) {
  using D = dvec<W>;
  InOrderFold<PreconditionDots<double>, PreconditionPlus> sum;
  auto one = [&](index_t q) {
    sum.add(precondition_particle(p, b, inc, w, kmin, zx, zy, spring_diag, q));
  };
  const D km = splat_as<D>(kmin);
  index_t q = lo;
  for (; spring_diag && q + W <= hi; q += W) {
    const D ks = load<D>(spring_diag + q);
    if (any(ks < D{})) {  // a broken spring: its particle walks its springs
      for (int l = 0; l < W; ++l) one(q + l);
      continue;
    }
    const D fx = load<D>(p.fx + q), fy = load<D>(p.fy + q);
    D oz = fx * load<D>(zx + q) + fy * load<D>(zy + q);
    D kx = ks, ky = ks;
    if (w.active) {
      D wfx{}, wfy{};
      add_wall_force_lanes(w, load<D>(p.x + q), load<D>(p.y + q), load<D>(p.radius + q), wfx,
                           wfy, &kx, &ky);
    }
    D nzx = fx / (kx > km ? kx : km);
    D nzy = fy / (ky > km ? ky : km);
    D nz = fx * nzx + fy * nzy;
    if (p.flags && any_byte<W>(p.flags + q)) {
      const auto fixed = flag_lanes<D>(p.flags + q, particle_fixed);
      nzx = fixed ? D{} : nzx;
      nzy = fixed ? D{} : nzy;
      nz = fixed ? D{} : nz;
      oz = fixed ? D{} : oz;
    }
    store(zx + q, nzx);
    store(zy + q, nzy);
    sum.add_lanes(nz, oz);
  }
  for (; q < hi; ++q) one(q);
  return sum.acc;
}

// free_max_dot of particles lo .. hi - 1 (d not null), folded in order.
template <int W>
inline MaxDot<double> free_max_dot_range(ParticleViewT<double> p, const double* dx,
                                         const double* dy, index_t lo, index_t hi) {
  using D = dvec<W>;
  InOrderFold<MaxDot<double>, MaxDotJoin> sum;
  index_t q = lo;
  for (; q + W <= hi; q += W) {
    const D fx = load<D>(p.fx + q), fy = load<D>(p.fy + q);
    const D ax = fabs(fx), ay = fabs(fy);
    D m = ax < ay ? ay : ax;
    D dot = fx * load<D>(dx + q) + fy * load<D>(dy + q);
    if (p.flags && any_byte<W>(p.flags + q)) {
      const auto fixed = flag_lanes<D>(p.flags + q, particle_fixed);
      m = fixed ? D{} : m;
      dot = fixed ? D{} : dot;
    }
    sum.add_lanes(m, dot);
  }
  for (; q < hi; ++q) sum.add(free_max_dot(p, dx, dy, q));
  return sum.acc;
}

// update_direction's d <- z + beta d on particles lo .. hi - 1, with max |d component| and
// F . d (0 on fixed particles) folded in order.
template <int W>
inline MaxDot<double> update_direction_range(ParticleViewT<double> p, const double* zx,
                                             const double* zy, double beta, double* dx,
                                             double* dy, index_t lo, index_t hi) {
  using D = dvec<W>;
  InOrderFold<MaxDot<double>, MaxDotJoin> sum;
  const D bv = splat_as<D>(beta);
  index_t q = lo;
  for (; q + W <= hi; q += W) {
    const D nx = load<D>(zx + q) + bv * load<D>(dx + q);
    const D ny = load<D>(zy + q) + bv * load<D>(dy + q);
    store(dx + q, nx);
    store(dy + q, ny);
    const D ax = fabs(nx), ay = fabs(ny);
    D dot = load<D>(p.fx + q) * nx + load<D>(p.fy + q) * ny;
    if (p.flags && any_byte<W>(p.flags + q))
      dot = flag_lanes<D>(p.flags + q, particle_fixed) ? D{} : dot;
    sum.add_lanes(ax < ay ? ay : ax, dot);
  }
  for (; q < hi; ++q) sum.add(update_direction_at(p, zx, zy, beta, dx, dy, q));
  return sum.acc;
}

}  // namespace hf::simd4
#endif
