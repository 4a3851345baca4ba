// add_wall_force (particle_force.hpp) for a vector of particles at a time (simd4.hpp, four or
// eight lanes): per lane the same operations in the same order, so the same bits.
// Shared by the stencil force's bulk rows (stencil_row_simd4.hpp) and the CSR force gather
// (csr_force_simd4.hpp).
#pragma once
#include "hydrofrac/kernels/particle_force.hpp"
#include "hydrofrac/kernels/simd4.hpp"

#if HF_SIMD4
namespace hf::simd4 {

// The contacts of a vector of particles at (xq, yq) with radii r against the active walls of w:
// each wall a particle overlaps pushes it back by k_w times the overlap, into (fx, fy). With
// kx and ky (not null), the walls' stiffness k_w is added there too, on the wall's axis. A wall
// that no lane touches costs one test.
template <class D>
[[gnu::always_inline]] inline void add_wall_force_lanes(const WallsT<double>& w, D xq, D yq, D r,
                                                        D& fx, D& fy, D* kx = nullptr,
                                                        D* ky = nullptr) {
  const D wk = splat_as<D>(w.k);
  auto wall = [&](unsigned bit, D depth, D& f, D* kf, bool push) __attribute__((always_inline)) {
    if (!(w.active & bit)) return;
    const mask_of<D> touch = depth > D{};
    if (!any(touch)) return;
    f = touch ? (push ? f + wk * depth : f - wk * depth) : f;
    if (kf) *kf = touch ? *kf + wk : *kf;
  };
  wall(wall_left, splat_as<D>(w.left) - (xq - r), fx, kx, true);
  wall(wall_right, (xq + r) - splat_as<D>(w.right), fx, kx, false);
  wall(wall_bottom, splat_as<D>(w.bottom) - (yq - r), fy, ky, true);
  wall(wall_top, (yq + r) - splat_as<D>(w.top), fy, ky, false);
}

}  // namespace hf::simd4
#endif
