// Per-particle virial stress of the spring lattice (SPEC.md section 2):
//   sigma_i = (1/A_i) sum_j 1/2 (x_j - x_i) (x) f_ij   (+ wall contacts, lever arm r n),
// A_i = sqrt(3)/2 a^2, f_ij the spring/contact force on i. Sign convention: POSITIVE =
// EXTENSIONAL (tension), as in the paper. External (seepage) and body forces are not part
// of it: this is the effective, solid-skeleton stress. Units [Pa] per unit thickness l.
#pragma once
#include <cmath>
#include <type_traits>

#include "hydrofrac/exec/parallel.hpp"
#include "hydrofrac/kernels/csr_force_simd4.hpp"
#include "hydrofrac/kernels/lattice_forces.hpp"
#include "hydrofrac/kernels/simd4.hpp"
#include "hydrofrac/kernels/wall_force_simd4.hpp"
#include "hydrofrac/kernels/views.hpp"

namespace hf {

template <class T>
struct StressViewT {
  T* sxx = nullptr;  T* syy = nullptr;  T* sxy = nullptr;  // [Pa], > 0 extensional
  index_t n = 0;
};
using StressView = StressViewT<real>;

// Principal stresses s1 >= s2 (positive extensional), mean (s1 + s2)/2, differential
// s1 - s2, and the angle of the s1 axis from +x [rad] in (-pi/2, pi/2].
template <class T>
struct PrincipalStress {
  T s1, s2, mean, differential, angle;
};

template <class T>
inline PrincipalStress<T> principal_stress(T sxx, T syy, T sxy) {
  const T m = T(0.5) * (sxx + syy);
  const T h = T(0.5) * (sxx - syy);
  const T rad = std::sqrt(h * h + sxy * sxy);
  const T ang = (rad > T(0)) ? T(0.5) * std::atan2(sxy, h) : T(0);
  return {m + rad, m - rad, m, T(2) * rad, ang};
}

// Virial stress of particle q times its area (sum of 1/2 (x_o - x_q) (x) f and the wall
// contacts): {sxx, syy, sxy} * A_i [N/m * m].
template <class T>
struct StressSum {
  T xx, yy, xy;
};
template <class T>
inline StressSum<T> particle_stress_sum(ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc,
                                        WallsT<T> w, index_t q) {
  T sxx = 0, syy = 0, sxy = 0;
  const T xq = p.x[q], yq = p.y[q];
  for (index_t c = inc.first[q]; c < inc.first[q + 1]; ++c) {
    const index_t e = inc.bond[c], o = other_end(b, e, q);
    const T dx = p.x[o] - xq, dy = p.y[o] - yq;
    const T len = std::sqrt(dx * dx + dy * dy);
    const T f = bond_tension(len, b.rest[e], b.k[e], b.broken[e] != 0);
    if (len > T(0)) {
      const T sc = T(0.5) * f / len;  // 1/2 (x_o - x_q) (x) f, f = (f/len)(dx, dy)
      sxx += sc * dx * dx;
      syy += sc * dy * dy;
      sxy += sc * dx * dy;
    }
  }
  // Walls: contact point at r n (n the outward normal), force f along -n.
  T fx = 0, fy = 0, kx = 0, ky = 0;
  add_wall_force(w, xq, yq, p.radius[q], fx, fy, kx, ky);
  const T r = p.radius[q];
  const T lx = fx > T(0) ? -r : (fx < T(0) ? r : T(0));
  const T ly = fy > T(0) ? -r : (fy < T(0) ? r : T(0));
  return {sxx + lx * fx, syy + ly * fy, sxy};
}

// sigma of every particle into out (area = A_i, the same for all particles, [m^2 per m]).
template <class Space, class T>
void particle_stress(Space s, ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc, WallsT<T> w,
                     T area, StressViewT<T> out) {
  const T inv_area = T(1) / area;
  parallel_for(s, p.n, [=](index_t q) {
    const StressSum<T> t = particle_stress_sum(p, b, inc, w, q);
    out.sxx[q] = t.xx * inv_area;
    out.syy[q] = t.yy * inv_area;
    out.sxy[q] = t.xy * inv_area;
  });
}

// Sums over all particles of the mean stress (s1 + s2)/2 and the differential stress
// s1 - s2 [Pa], without storing the field (deterministic reduction).
template <class T>
struct StressMeans {
  T mean = 0, differential = 0;
};
struct StressMeansPlus {
  template <class T>
  constexpr StressMeans<T> operator()(StressMeans<T> a, StressMeans<T> c) const {
    return {a.mean + c.mean, a.differential + c.differential};
  }
};

// Particle q's terms of those sums.
template <class T>
inline StressMeans<T> particle_stress_means(ParticleViewT<T> p, BondViewT<T> b,
                                            IncidenceView inc, const WallsT<T>& w, T inv_area,
                                            index_t q) {
  const StressSum<T> t = particle_stress_sum(p, b, inc, w, q);
  const PrincipalStress<T> ps =
      principal_stress(t.xx * inv_area, t.yy * inv_area, t.xy * inv_area);
  return {ps.mean, ps.differential};
}

#if HF_SIMD4
namespace simd4 {
// stress_invariant_sums' fold over particles lo .. hi - 1 (parallel_reduce's: the first
// particle's terms joined in order with the others'), four particles at a time in lanes
// (csr_force_simd4.hpp's incidence walk): per lane particle_stress_means' operations in its
// order, then the lanes' terms joined one by one. The same bits (test_lattice_kernels.cpp);
// scalar, each bond's root and division twice a particle, the sums took about a sixth of the
// point-source step at the paper's size (24 December).
inline StressMeans<double> stress_means_range(ParticleViewT<double> p, BondViewT<double> b,
                                              IncidenceView inc, const WallsT<double>& w,
                                              double inv_area, index_t lo, index_t hi) {
  InOrderFold<StressMeans<double>, StressMeansPlus> sum;
  index_t q = lo;
  for (; q + 4 <= hi; q += 4) {
    const index_t qs[4] = {q, q + 1, q + 2, q + 3};
    const d4 xq = load(p.x + q), yq = load(p.y + q), r = load(p.radius + q);
    d4 sxx{}, syy{}, sxy{};
    for_incidences4(b, inc, qs, [&](const index_t (&e)[4], const index_t (&o)[4], m4)
                                    __attribute__((always_inline)) {
      const d4 dx = load_lanes(p.x, o) - xq, dy = load_lanes(p.y, o) - yq;
      const d4 len = simd4::sqrt(dx * dx + dy * dy);
      const d4 stretch = len - load_lanes(b.rest, e);
      d4 f = load_lanes(b.k, e) * stretch;  // bond_tension
      if (b.broken[e[0]] | b.broken[e[1]] | b.broken[e[2]] | b.broken[e[3]])
        f = (broken_lanes(b, e) & ~(stretch < d4{})) ? d4{} : f;
      const m4 apart = len > d4{};  // (inactive lanes: len = 0)
      const d4 sc = splat_as<d4>(0.5) * f / len;
      sxx = apart ? sxx + sc * dx * dx : sxx;
      syy = apart ? syy + sc * dy * dy : syy;
      sxy = apart ? sxy + sc * dx * dy : sxy;
    });
    d4 fx{}, fy{};
    if (w.active) add_wall_force_lanes(w, xq, yq, r, fx, fy);
    const d4 lx = fx > d4{} ? -r : (fx < d4{} ? r : d4{});
    const d4 ly = fy > d4{} ? -r : (fy < d4{} ? r : d4{});
    const d4 ia = splat_as<d4>(inv_area), half = splat_as<d4>(0.5);
    const d4 xx = (sxx + lx * fx) * ia, yy = (syy + ly * fy) * ia, xy = sxy * ia;
    const d4 h = half * (xx - yy);  // principal_stress
    const d4 mean = half * (xx + yy);
    const d4 differential = splat_as<d4>(2) * simd4::sqrt(h * h + xy * xy);
    sum.add_lanes(mean, differential);
  }
  for (; q < hi; ++q) sum.add(particle_stress_means(p, b, inc, w, inv_area, q));
  return sum.acc;
}
}  // namespace simd4
#endif

// In double where the target has AVX, four particles at a time (simd4::stress_means_range):
// the same bits.
template <class Space, class T>
StressMeans<T> stress_invariant_sums(Space s, ParticleViewT<T> p, BondViewT<T> b,
                                     IncidenceView inc, WallsT<T> w, T area) {
  const T inv_area = T(1) / area;
#if HF_SIMD4
  if constexpr (std::is_same_v<T, double>)
    return parallel_reduce_blocks(
        s, p.n,
        [=](index_t lo, index_t hi) {
          return simd4::stress_means_range(p, b, inc, w, inv_area, lo, hi);
        },
        StressMeans<T>{}, StressMeansPlus{});
#endif
  return parallel_reduce(
      s, p.n, [=](index_t q) { return particle_stress_means(p, b, inc, w, inv_area, q); },
      StressMeans<T>{}, StressMeansPlus{});
}

// Per-particle mean stress (s1 + s2)/2, differential stress s1 - s2 and s1 angle [rad].
template <class Space, class T>
void stress_invariants(Space s, StressViewT<T> st, T* mean, T* differential, T* angle) {
  parallel_for(s, st.n, [=](index_t q) {
    const PrincipalStress<T> ps = principal_stress(st.sxx[q], st.syy[q], st.sxy[q]);
    mean[q] = ps.mean;
    differential[q] = ps.differential;
    angle[q] = ps.angle;
  });
}

}  // namespace hf
