// The per-bond passes over any bond list (lattice_forces.hpp's bond_forces and
// bond_strength_ratio) W bonds at a time in explicit vectors (simd4.hpp): the bonds' rest, k,
// strength and broken flags are contiguous and load as vectors, the ends' positions lane by
// lane (load_at: four scalar loads per four lanes, not a hardware gather). The square roots and
// divisions, which held the scalar pass (one bond each, about 12 cycles a bond in cache on
// the Zen 5 VM), then run W at a time. Per lane the scalar pass's operations in its order:
// the same bits (test_lattice_kernels.cpp compares them).
#pragma once
#include <type_traits>

#include "hydrofrac/kernels/particle_force.hpp"
#include "hydrofrac/kernels/simd4.hpp"
#include "hydrofrac/kernels/views.hpp"

#if HF_SIMD4

namespace hf::simd4 {

// As many floats as D has lanes.
using f4 = float __attribute__((vector_size(16)));
using f8 = float __attribute__((vector_size(32)));
// lanes<D> floats from p, each widened to double (exactly, as the scalar code's promotion).
template <class D>
inline D load_widened(const float* p) {
  std::conditional_t<lanes<D> == 4, f4, f8> v;
  __builtin_memcpy(&v, p, sizeof v);
  return __builtin_convertvector(v, D);
}

// Bonds e .. e + W - 1: the vector from end i to end j, and its length (bond_scale's, at
// q = i, o = j).
template <class D>
struct BondGeometry {
  D dx, dy, len;
};
template <class D>
inline BondGeometry<D> bond_geometry(ParticleViewT<double> p, BondViewT<double> b, index_t e) {
  const D dx = load_at<D>(p.x, b.j + e) - load_at<D>(p.x, b.i + e);
  const D dy = load_at<D>(p.y, b.j + e) - load_at<D>(p.y, b.i + e);
  return {dx, dy, simd4::sqrt(dx * dx + dy * dy)};
}

// scale[e] <- bond_scale(p, b, e) for bonds lo .. hi - 1 (bond_forces' pass).
template <int W>
inline void bond_scales_range(ParticleViewT<double> p, BondViewT<double> b, double* scale,
                              index_t lo, index_t hi) {
  using D = dvec<W>;
  index_t e = lo;
  for (; e + W <= hi; e += W) {
    const BondGeometry<D> g = bond_geometry<D>(p, b, e);
    const D stretch = g.len - load<D>(b.rest + e);
    D f = load<D>(b.k + e) * stretch;  // bond_tension
    if (any_byte<W>(b.broken + e))
      f = (nonzero_bytes<D>(b.broken + e) & ~(stretch < D{})) ? D{} : f;
    store(scale + e, g.len > D{} ? f / g.len : D{});  // spring_scale
  }
  for (; e < hi; ++e) scale[e] = bond_scale(p, b, e);
}

// ratio[e] <- tension / strength of bonds lo .. hi - 1, 0 for broken ones
// (bond_strength_ratio's pass).
template <int W>
inline void strength_ratios_range(ParticleViewT<double> p, BondViewT<double> b, double* ratio,
                                  index_t lo, index_t hi) {
  using D = dvec<W>;
  index_t e = lo;
  for (; e + W <= hi; e += W) {
    const BondGeometry<D> g = bond_geometry<D>(p, b, e);
    D r = load<D>(b.k + e) * (g.len - load<D>(b.rest + e)) / load_widened<D>(b.strength + e);
    if (any_byte<W>(b.broken + e)) r = nonzero_bytes<D>(b.broken + e) ? D{} : r;
    store(ratio + e, r);
  }
  for (; e < hi; ++e) ratio[e] = bond_strength_ratio_at(p, b, e);
}

}  // namespace hf::simd4

#endif
