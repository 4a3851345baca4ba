// The stencil force's edge particles (lattice_stencil.hpp: the bottom and top rows and the two
// columns at either end of the others) four at a time in double vectors (simd4.hpp). A run of
// them, q0 + k stride, is an edge column's rows of one parity (stride 2 nx) or a bottom or top
// row's interior (stride 1): along it every particle has the same bonds, at indices that grow
// by a fixed step per particle, so the first two particles' bonds (for_each_bond: the
// lattice's offsets, in the CSR order) name every other's. Each of four lanes takes the k-th
// bond of its particle in one vector step: per lane the same operations in the same order as
// gather_particle_force_direct, the same bits. One at a time, the edges (6 % of
// the particles at the paper's size) took a fifth of the stencil force's time, 8.6 of their
// 20.6 ns per particle in for_each_bond's branches and index arithmetic (the log, 24
// December).
#pragma once
#include "hydrofrac/kernels/lattice_forces.hpp"
#include "hydrofrac/kernels/simd4.hpp"
#include "hydrofrac/kernels/stencil_row_simd4.hpp"
#include "hydrofrac/kernels/views.hpp"
#include "hydrofrac/kernels/wall_force_simd4.hpp"

#if HF_SIMD4
#include <cstddef>

namespace hf::simd4 {

// Net force into p.fx, p.fy of particles q0 + k stride, k < count, of the lattice st, whose
// bonds' indices and other ends are linear in k (a run as above).
inline void stencil_edge_run(ParticleViewT<double> p, BondViewT<double> b, LatticeStencil st,
                             const WallsT<double>& w, BodyForceT<double> g, index_t q0,
                             index_t stride, index_t count) {
  index_t k = 0;
  if (count >= 4) {
    std::ptrdiff_t e[6], o[6], de[6];  // particle q0's bonds; their index step per particle
    int n = 0, n1 = 0;
    for_each_bond(b, st, q0, [&](index_t be, index_t bo) {
      e[n] = be;
      o[n++] = bo;
    });
    for_each_bond(b, st, q0 + stride, [&](index_t be, index_t) {
      if (n1 < n) de[n1] = be - e[n1];
      ++n1;
    });
    // the last particle's bonds where the steps say (else the run is not one: one at a time)
    const std::ptrdiff_t ds = stride, last = count - 1;
    bool linear = n1 == n;
    int nl = 0;
    for_each_bond(b, st, q0 + last * stride, [&](index_t be, index_t bo) {
      linear = linear && nl < n && be == e[nl] + last * de[nl] && bo == o[nl] + last * ds;
      ++nl;
    });
    linear = linear && nl == n;
    for (; linear && k + 4 <= count; k += 4) {
      const std::ptrdiff_t q = q0 + k * ds;
      const d4 xq = gather<d4>(p.x + q, ds), yq = gather<d4>(p.y + q, ds);
      d4 fx{}, fy{};
      for (int c = 0; c < n; ++c) {
        const std::ptrdiff_t ec = e[c] + k * de[c], oc = o[c] + k * ds;
        const d4 dx = gather<d4>(p.x + oc, ds) - xq, dy = gather<d4>(p.y + oc, ds) - yq;
        const std::uint8_t* br = b.broken + ec;
        const m4 broken = {br[0] ? -1 : 0, br[de[c]] ? -1 : 0, br[2 * de[c]] ? -1 : 0,
                           br[3 * de[c]] ? -1 : 0};
        const d4 sc = spring_scale_lanes(dx, dy, gather<d4>(b.rest + ec, de[c]),
                                         gather<d4>(b.k + ec, de[c]),
                                         any(broken) ? &broken : nullptr);
        fx += sc * dx;
        fy += sc * dy;
      }
      if (w.active) add_wall_force_lanes(w, xq, yq, gather<d4>(p.radius + q, ds), fx, fy);
      fx += splat_as<d4>(g.fx);
      fy += splat_as<d4>(g.fy);
      if (p.fext_x) fx += gather<d4>(p.fext_x + q, ds);
      if (p.fext_y) fy += gather<d4>(p.fext_y + q, ds);
      scatter(p.fx + q, ds, fx);
      scatter(p.fy + q, ds, fy);
    }
  }
  for (; k < count; ++k) gather_particle_force_direct(p, b, st, w, g, q0 + k * stride);
}

}  // namespace hf::simd4
#endif
