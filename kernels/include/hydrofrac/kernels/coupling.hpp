// Two-way particle <-> grid coupling (SPEC.md section 4, the paper's eqs. 7, 10-13):
// particles are binned into grid cells, spread onto the four nodes of their cell with the
// tent (cloud-in-cell) weight to give solid fraction, porosity, Kozeny-Carman permeability,
// number density and solid velocity; the nodal pressure gradient comes back to the
// particles as a seepage force. Every pass is a gather (owner computes), so the bits do not
// depend on the thread count. Scratch arrays are the caller's; nothing here allocates.
#pragma once
#include <algorithm>
#include <cmath>

#include "hydrofrac/exec/parallel.hpp"
#include "hydrofrac/kernels/views.hpp"

namespace hf {

// Particles sorted by grid cell (CSR). Cell (ci, cj), ci in [0, nx-1), cj in [0, ny-1), is
// the square between nodes (ci, cj) and (ci+1, cj+1); its index is cj*(nx-1) + ci.
struct CellBinsView {
  index_t* cell = nullptr;      // n_particles: cell of each particle
  index_t* first = nullptr;     // n_cells + 1 offsets into sorted
  index_t* sorted = nullptr;    // n_particles: particle indices, by cell, ascending within
  index_t n_particles = 0;
  index_t n_cells = 0;
};

// Where a particle sits in the grid: its cell and its tent coordinates in [0, 1].
// Particles outside the grid (the lattice overhangs it by a/4) are clamped onto its edge,
// so their weights still sum to one.
template <class T>
struct CellPosition {
  index_t ci, cj;
  T fx, fy;  // position within the cell, 0 at node (ci, cj), 1 at node (ci+1, cj+1)
};

template <class T>
inline CellPosition<T> cell_position(T x, T y, index_t nx, index_t ny, T dx, T x0, T y0) {
  const T inv = T(1) / dx;
  const T gx = std::clamp((x - x0) * inv, T(0), T(nx - 1));
  const T gy = std::clamp((y - y0) * inv, T(0), T(ny - 1));
  const index_t ci = std::min<index_t>(static_cast<index_t>(gx), nx - 2);
  const index_t cj = std::min<index_t>(static_cast<index_t>(gy), ny - 2);
  return {ci, cj, gx - T(ci), gy - T(cj)};
}

// Tent weight of node (ci + di, cj + dj), di, dj in {0, 1}, for a particle at (fx, fy).
template <class T>
inline T tent_weight(T fx, T fy, index_t di, index_t dj) {
  return (di ? fx : T(1) - fx) * (dj ? fy : T(1) - fy);
}

// Bins the particles by cell: a stable counting sort on the calling thread (O(n); the cell
// index pass runs on `s`). Measured at 1.15e6 particles: 2.6 ms, a tenth of the deposit
// that follows; a two-level parallel counting sort (runs x bands) was 5x slower on one
// thread and no faster on two, so the sort stays serial. bins.cell, bins.first and
// bins.sorted must hold n_particles, (nx-1)(ny-1)+1 and n_particles entries.
template <class Space, class T>
void bin_particles(Space s, ParticleViewT<T> p, GridViewT<T> g, CellBinsView bins) {
  const index_t nx = g.nx, ny = g.ny;
  const T dx = g.dx, x0 = g.x0, y0 = g.y0;
  index_t* cell = bins.cell;
  parallel_for(s, p.n, [=](index_t q) {
    const auto c = cell_position(p.x[q], p.y[q], nx, ny, dx, x0, y0);
    cell[q] = c.cj * (nx - 1) + c.ci;
  });
  std::fill(bins.first, bins.first + bins.n_cells + 1, index_t(0));
  for (index_t q = 0; q < p.n; ++q) ++bins.first[cell[q] + 1];
  for (index_t c = 0; c < bins.n_cells; ++c) bins.first[c + 1] += bins.first[c];
  // Use first[c] as the fill cursor (walking particles in order keeps each cell's list
  // ascending), which leaves first[c] at the end of cell c; shift back afterwards.
  for (index_t q = 0; q < p.n; ++q) bins.sorted[bins.first[cell[q]]++] = q;
  for (index_t c = bins.n_cells; c > 0; --c) bins.first[c] = bins.first[c - 1];
  bins.first[0] = 0;
}

// Parameters of the particles -> grid pass.
template <class T>
struct DepositParams {
  T area_factor = T(2) / T(3);       // 2D area fraction -> 3D-like solid fraction (sec. 2.6)
  T grain_diameter = T(1e-6);        // Kozeny-Carman hydraulic grain size d [m] (eq. 7)
  T cutoff = T(0.15);                // solid fraction floor used in eq. 7 only
  T min_porosity = T(0.01);          // porosity floor: the tent estimate can exceed a solid
                                     // fraction of 1 on fine grids (ratio ~1) and edges
  T dt = 0;                          // step for solid velocity; <= 0: no velocity pass
  const T* permeability_factor = nullptr;  // per node multiplier of K (layers), or null
};

// Kozeny-Carman permeability, eq. 7: K = d^2 (1 - rho)^3 / (180 rho^2), rho floored at cutoff.
template <class T>
inline T kozeny_carman(T solid_fraction, T grain_diameter, T cutoff) {
  const T rho = std::max(solid_fraction, cutoff);
  const T phi = T(1) - rho;
  return grain_diameter * grain_diameter * phi * phi * phi / (T(180) * rho * rho);
}

// Control area of node (i, j): dx^2, halved on edges, quartered at corners [m^2].
template <class T>
inline T node_control_area(index_t i, index_t j, index_t nx, index_t ny, T dx) {
  const T wx = (i == 0 || i == nx - 1) ? T(0.5) : T(1);
  const T wy = (j == 0 || j == ny - 1) ? T(0.5) : T(1);
  return wx * wy * dx * dx;
}

// Particles -> grid (eqs. 10-12). For every node o, over the particles of its (up to four)
// neighbouring cells with tent weights s:
//   solid_fraction = min(area_factor * sum(s * pi r_f^2) / A_o, 1 - min_porosity),
//   porosity = 1 - solid_fraction,
//   permeability   = kozeny_carman(solid_fraction) * factor, number_density = sum(s) / A_o
//   [particles per m^2], and with dt > 0 the solid velocity sum(s v) / sum(s), v = (x -
//   x_prev) / dt [m/s] (zero where no particle reaches the node).
template <class Space, class T>
void deposit_particles(Space s, ParticleViewT<T> p, GridViewT<T> g, CellBinsView bins,
                       DepositParams<T> prm) {
  const index_t nx = g.nx, ny = g.ny;
  const T dx = g.dx, x0 = g.x0, y0 = g.y0;
  const T pi = T(3.14159265358979323846);
  const bool velocity = prm.dt > 0 && g.vsx && g.vsy;
  const T inv_dt = velocity ? T(1) / prm.dt : T(0);
  parallel_for(s, Extent2{nx, ny}, [=](index_t i, index_t j) {
    T area = 0, count = 0, mx = 0, my = 0;
    for (index_t cj = std::max<index_t>(j - 1, 0); cj <= std::min<index_t>(j, ny - 2); ++cj) {
      for (index_t ci = std::max<index_t>(i - 1, 0); ci <= std::min<index_t>(i, nx - 2); ++ci) {
        const index_t c = cj * (nx - 1) + ci;
        for (index_t k = bins.first[c]; k < bins.first[c + 1]; ++k) {
          const index_t q = bins.sorted[k];
          const auto cp = cell_position(p.x[q], p.y[q], nx, ny, dx, x0, y0);
          const T w = tent_weight(cp.fx, cp.fy, i - ci, j - cj);
          const T rf = p.fluid_radius[q];
          area += w * pi * rf * rf;
          count += w;
          if (velocity) {
            mx += w * (p.x[q] - p.x_prev[q]);
            my += w * (p.y[q] - p.y_prev[q]);
          }
        }
      }
    }
    const index_t o = j * nx + i;
    const T inv_area = T(1) / node_control_area(i, j, nx, ny, dx);
    const T rho = std::min(prm.area_factor * area * inv_area, T(1) - prm.min_porosity);
    g.solid_fraction[o] = rho;
    g.porosity[o] = T(1) - rho;
    T K = kozeny_carman(rho, prm.grain_diameter, prm.cutoff);
    if (prm.permeability_factor) K *= prm.permeability_factor[o];
    g.permeability[o] = K;
    if (g.number_density) g.number_density[o] = count * inv_area;
    if (velocity) {
      g.vsx[o] = count > 0 ? mx * inv_dt / count : T(0);
      g.vsy[o] = count > 0 ? my * inv_dt / count : T(0);
    }
  });
}

// Nodal pressure gradient [Pa/m]: central differences inside, one-sided on the boundary.
template <class Space, class T>
void pressure_gradient(Space s, GridViewT<T> g, T* gx, T* gy) {
  const index_t nx = g.nx, ny = g.ny;
  const T inv = T(1) / g.dx;
  const T* P = g.P;
  parallel_for(s, Extent2{nx, ny}, [=](index_t i, index_t j) {
    const index_t o = j * nx + i;
    const index_t il = i > 0 ? o - 1 : o, ir = i < nx - 1 ? o + 1 : o;
    const index_t jd = j > 0 ? o - nx : o, ju = j < ny - 1 ? o + nx : o;
    const T span_x = (i > 0 && i < nx - 1) ? T(2) : T(1);
    const T span_y = (j > 0 && j < ny - 1) ? T(2) : T(1);
    gx[o] = (P[ir] - P[il]) * inv / span_x;
    gy[o] = (P[ju] - P[jd]) * inv / span_y;
  });
}

// Grid -> particles, eq. 13: f_i = -sum_k s(x_i - x_k) (grad P / n)_k over the four nodes of
// the particle's cell, n the number density [1/m^2]; nodes with n = 0 contribute nothing.
// The force is per metre of thickness [N/m] and is written to fext_x, fext_y (overwriting).
// Summed over particles it is -sum_k grad P_k A_k, the quadrature of -integral grad P dA.
template <class Space, class T>
void seepage_force(Space s, ParticleViewT<T> p, GridViewT<T> g, const T* gx, const T* gy) {
  const index_t nx = g.nx, ny = g.ny;
  const T dx = g.dx, x0 = g.x0, y0 = g.y0;
  const T* n = g.number_density;
  parallel_for(s, p.n, [=](index_t q) {
    const auto cp = cell_position(p.x[q], p.y[q], nx, ny, dx, x0, y0);
    T fx = 0, fy = 0;
    for (index_t dj = 0; dj < 2; ++dj) {
      for (index_t di = 0; di < 2; ++di) {
        const index_t o = (cp.cj + dj) * nx + cp.ci + di;
        if (!(n[o] > 0)) continue;
        const T w = tent_weight(cp.fx, cp.fy, di, dj) / n[o];
        fx -= w * gx[o];
        fy -= w * gy[o];
      }
    }
    p.fext_x[q] = fx;
    p.fext_y[q] = fy;
  });
}

}  // namespace hf
