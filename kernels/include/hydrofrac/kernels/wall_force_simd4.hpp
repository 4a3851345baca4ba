// add_wall_force (particle_force.hpp) for four particles at a time, in four-lane double
// vectors (simd4.hpp): per lane the same operations in the same order, so the same bits.
// Shared by the stencil force's bulk rows (stencil_row_simd4.hpp) and the CSR force gather
// (csr_force_simd4.hpp).
#pragma once
#include "hydrofrac/kernels/particle_force.hpp"
#include "hydrofrac/kernels/simd4.hpp"

#if HF_SIMD4
namespace hf::simd4 {

// The contacts of four particles at (xq, yq) with radii r against the active walls of w:
// each wall a particle overlaps pushes it back by k_w times the overlap, into (fx, fy). With
// kx and ky (not null), the walls' stiffness k_w is added there too, on the wall's axis. A wall
// that no lane touches costs one test.
[[gnu::always_inline]] inline void add_wall_force4(const WallsT<double>& w, d4 xq, d4 yq, d4 r,
                                                   d4& fx, d4& fy, d4* kx = nullptr,
                                                   d4* ky = nullptr) {
  const d4 wk = splat(w.k);
  auto wall = [&](unsigned bit, d4 depth, d4& f, d4* kf, bool push)
                  __attribute__((always_inline)) {
    if (!(w.active & bit)) return;
    const m4 touch = depth > d4{};
    if (!any(touch)) return;
    f = touch ? (push ? f + wk * depth : f - wk * depth) : f;
    if (kf) *kf = touch ? *kf + wk : *kf;
  };
  wall(wall_left, splat(w.left) - (xq - r), fx, kx, true);
  wall(wall_right, (xq + r) - splat(w.right), fx, kx, false);
  wall(wall_bottom, splat(w.bottom) - (yq - r), fy, ky, true);
  wall(wall_top, (yq + r) - splat(w.top), fy, ky, false);
}

}  // namespace hf::simd4
#endif
