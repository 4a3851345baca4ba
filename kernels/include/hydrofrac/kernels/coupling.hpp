// Two-way particle <-> grid coupling (SPEC.md section 4, the paper's eqs. 7, 10-13):
// particles are binned into grid cells, spread onto the four nodes of their cell with the
// tent (cloud-in-cell) weight to give solid fraction, porosity, Kozeny-Carman permeability,
// number density and solid velocity; the nodal pressure gradient comes back to the
// particles as a seepage force. Every pass is a gather (owner computes), so the bits do not
// depend on the thread count. Scratch arrays are the caller's; nothing here allocates.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

#include "hydrofrac/exec/parallel.hpp"
#include "hydrofrac/kernels/views.hpp"

namespace hf {

// Particles grouped by row of grid cells. Cell (ci, cj), ci in [0, nx-1), cj in [0, ny-1),
// is the square between nodes (ci, cj) and (ci+1, cj+1). The binning deals the particles
// in `chunks` contiguous runs (one per thread is enough) and leaves, for every cell row,
// its particle indices in ascending order in by_row; row_counts ends up holding each
// chunk's end in each row (cell_row_begin / cell_row_end read the row's range).
struct CellBinsView {
  index_t* by_row = nullptr;      // n_particles: particle indices by cell row, ascending
  index_t* row_counts = nullptr;  // chunks * n_rows
  index_t n_particles = 0;
  index_t n_rows = 0;             // ny - 1
  index_t chunks = 1;
};

// Entries of row_counts a binning with `chunks` chunks needs.
inline std::ptrdiff_t bin_row_counts_size(index_t ny, index_t chunks) {
  return static_cast<std::ptrdiff_t>(std::max<index_t>(chunks, 1)) * (ny - 1);
}

// Where cell row cj's particles sit in by_row, after bin_particles: [begin, end).
inline index_t cell_row_end(CellBinsView bins, index_t cj) {
  const index_t last = std::max<index_t>(bins.chunks, 1) - 1;  // as bin_particles counts
  return bins.row_counts[static_cast<std::ptrdiff_t>(last) * bins.n_rows + cj];
}
inline index_t cell_row_begin(CellBinsView bins, index_t cj) {
  return cj > 0 ? cell_row_end(bins, cj - 1) : 0;
}

// Where a particle sits in the grid: its cell and its tent coordinates in [0, 1].
// Particles outside the grid (the lattice overhangs it by a/4) are clamped onto its edge,
// so their weights still sum to one.
template <class T>
struct CellPosition {
  index_t ci, cj;
  T fx, fy;  // position within the cell, 0 at node (ci, cj), 1 at node (ci+1, cj+1)
};

// Grid coordinate of v along one axis, in node spacings from the first node, clamped onto
// the grid [0, n - 1].
template <class T>
inline T grid_coordinate(T v, T v0, T dx, index_t n) {
  return std::clamp((v - v0) * (T(1) / dx), T(0), T(n - 1));
}

template <class T>
inline CellPosition<T> cell_position(T x, T y, index_t nx, index_t ny, T dx, T x0, T y0) {
  const T gx = grid_coordinate(x, x0, dx, nx);
  const T gy = grid_coordinate(y, y0, dx, ny);
  const index_t ci = std::min<index_t>(static_cast<index_t>(gx), nx - 2);
  const index_t cj = std::min<index_t>(static_cast<index_t>(gy), ny - 2);
  return {ci, cj, gx - T(ci), gy - T(cj)};
}

// Cell row of a particle: cell_position's cj, from y alone.
template <class T>
inline index_t cell_row(T y, index_t ny, T dx, T y0) {
  return std::min<index_t>(static_cast<index_t>(grid_coordinate(y, y0, dx, ny)), ny - 2);
}

// Cell column of a particle: cell_position's ci, from x alone.
template <class T>
inline index_t cell_column(T x, index_t nx, T dx, T x0) {
  return std::min<index_t>(static_cast<index_t>(grid_coordinate(x, x0, dx, nx)), nx - 2);
}

// Tent weight of node (ci + di, cj + dj), di, dj in {0, 1}, for a particle at (fx, fy).
template <class T>
inline T tent_weight(T fx, T fy, index_t di, index_t dj) {
  return (di ? fx : T(1) - fx) * (dj ? fy : T(1) - fy);
}

namespace detail {

// f(cj, q0, q1) for each run [q0, q1) of consecutive particles of [begin, end) in one cell
// row cj, in order (a lattice row is one run).
template <class T, class F>
inline void for_cell_row_runs(const T* y, index_t begin, index_t end, index_t ny, T dx, T y0,
                              F f) {
  index_t q0 = begin;
  while (q0 < end) {
    const index_t cj = cell_row(y[q0], ny, dx, y0);
    index_t q1 = q0 + 1;
    while (q1 < end && cell_row(y[q1], ny, dx, y0) == cj) ++q1;
    f(cj, q0, q1);
    q0 = q1;
  }
}

}  // namespace detail

// Bins the particles by cell row: a stable counting sort, every pass over the particles
// parallel on `s`:
//   1. per chunk of particles: a count per cell row;
//   2. (serial, chunks * rows) each chunk's offset in each row;
//   3. per chunk: particle indices into by_row, in particle order.
// Chunks cover ascending particle ranges, so every row's list ascends: the result is the
// same for any space, thread count and chunk count. Each chunk is walked in runs of one row
// (for_cell_row_runs; a lattice row is one run), each run counted and placed through a
// register, not by a chain of increments of one memory cell. The sort by cell within a row
// is the deposit's (it packs each row it touches). bins.by_row holds n_particles entries, bins.row_counts
// bin_row_counts_size(ny, bins.chunks).
template <class Space, class T>
void bin_particles(Space s, ParticleViewT<T> p, GridViewT<T> g, CellBinsView bins) {
  const index_t ny = g.ny, rows = ny - 1, n = p.n, chunks = std::max<index_t>(1, bins.chunks);
  const T dx = g.dx, y0 = g.y0;
  if constexpr (std::is_same_v<Space, Threads>)
    s.min_parallel = n >= s.min_parallel ? 0 : chunks + 1;
  index_t* counts = bins.row_counts;
  parallel_for(s, chunks, [=](index_t c) {
    index_t* count = counts + static_cast<std::ptrdiff_t>(c) * rows;
    std::fill(count, count + rows, index_t(0));
    detail::for_cell_row_runs(p.y, part_begin(n, chunks, c), part_begin(n, chunks, c + 1), ny,
                              dx, y0, [=](index_t cj, index_t q0, index_t q1) {
                                count[cj] += q1 - q0;
                              });
  });
  // Offsets: rows in order, chunks in order within a row.
  index_t at = 0;
  for (index_t cj = 0; cj < rows; ++cj)
    for (index_t c = 0; c < chunks; ++c) {
      index_t& k = counts[static_cast<std::ptrdiff_t>(c) * rows + cj];
      const index_t m = k;
      k = at;
      at += m;
    }
  index_t* by_row = bins.by_row;
  parallel_for(s, chunks, [=](index_t c) {
    index_t* cursor = counts + static_cast<std::ptrdiff_t>(c) * rows;
    detail::for_cell_row_runs(p.y, part_begin(n, chunks, c), part_begin(n, chunks, c + 1), ny,
                              dx, y0, [=](index_t cj, index_t q0, index_t q1) {
                                index_t to = cursor[cj];  // in a register along the run
                                for (index_t q = q0; q < q1; ++q) by_row[to++] = q;
                                cursor[cj] = to;
                              });
  });
  // Each chunk's cursor now sits at its end in every row: the last chunk's is the row's end.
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

// Most particles in one row of cells, after bin_particles: sizes the deposit scratch.
inline index_t max_cell_row_count(CellBinsView bins) {
  index_t most = 0;
  for (index_t cj = 0; cj < bins.n_rows; ++cj)
    most = std::max(most, cell_row_end(bins, cj) - cell_row_begin(bins, cj));
  return most;
}

// Scratch of deposit_particles with `slots` work items: per item, two packed cell rows of
// five values per particle (values) and nx offsets each (offsets).
template <class T>
struct DepositScratch {
  T* values = nullptr;         // deposit_values_size(bins, slots)
  index_t* offsets = nullptr;  // deposit_offsets_size(nx, slots)
};
inline std::ptrdiff_t deposit_values_size(CellBinsView bins, index_t slots) {
  return std::ptrdiff_t{10} * max_cell_row_count(bins) * std::max<index_t>(slots, 1);
}
inline std::ptrdiff_t deposit_offsets_size(index_t nx, index_t slots) {
  return std::ptrdiff_t{2} * nx * std::max<index_t>(slots, 1);
}

namespace detail {

// One row of cells with its particles sorted by cell, packed for the deposit: tent
// coordinates, fluid radius and displacement since the last step (x - x_prev, y - y_prev);
// cell ci's particles are [first[ci], first[ci + 1]).
template <class T>
struct PackedCellRow {
  T *fx, *fy, *rf, *ux, *uy;
  index_t* first;  // nx entries
};

template <class T>
PackedCellRow<T> packed_cell_row(T* values, index_t capacity, index_t* first) {
  return {values, values + capacity, values + 2 * capacity, values + 3 * capacity,
          values + 4 * capacity, first};
}

// Packs cell row cj: a stable counting sort of its by_row run by cell column (so each
// cell's particles keep ascending index order), with the values gathered on the way.
template <class T>
void pack_cell_row(ParticleViewT<T> p, GridViewT<T> g, CellBinsView bins, index_t cj,
                   bool velocity, PackedCellRow<T>& r) {
  const index_t nx = g.nx, ny = g.ny, width = nx - 1;
  const index_t begin = cell_row_begin(bins, cj), m = cell_row_end(bins, cj) - begin;
  const index_t* run = bins.by_row + begin;
  index_t* f = r.first;
  std::fill(f, f + nx, index_t(0));
  for (index_t k = 0; k < m; ++k) ++f[cell_column(p.x[run[k]], nx, g.dx, g.x0) + 1];
  for (index_t c = 1; c < width; ++c) f[c + 1] += f[c];
  // f[ci] is the fill cursor of cell ci: afterwards it sits at the cell's end; shift back.
  for (index_t k = 0; k < m; ++k) {
    const index_t q = run[k];
    const auto cp = cell_position(p.x[q], p.y[q], nx, ny, g.dx, g.x0, g.y0);
    const index_t at = f[cp.ci]++;
    r.fx[at] = cp.fx;
    r.fy[at] = cp.fy;
    r.rf[at] = p.fluid_radius[q];
    if (velocity) {
      r.ux[at] = p.x[q] - p.x_prev[q];
      r.uy[at] = p.y[q] - p.y_prev[q];
    }
  }
  for (index_t c = width - 1; c > 0; --c) f[c] = f[c - 1];
  f[0] = 0;
}

// Node sums over the particles of cell ci of a packed row, tent corner (di, dj).
template <class T>
struct NodeSums {
  T area = 0, count = 0, mx = 0, my = 0;
  void add(const PackedCellRow<T>& r, index_t ci, index_t di, index_t dj, bool velocity) {
    const T pi = T(3.14159265358979323846);
    for (index_t k = r.first[ci], k1 = r.first[ci + 1]; k < k1; ++k) {
      const T w = tent_weight(r.fx[k], r.fy[k], di, dj);
      const T rf = r.rf[k];
      area += w * pi * rf * rf;
      count += w;
      if (velocity) {
        mx += w * r.ux[k];
        my += w * r.uy[k];
      }
    }
  }
};

}  // namespace detail

// Particles -> grid (eqs. 10-12). For every node o, over the particles of its (up to four)
// neighbouring cells with tent weights s:
//   solid_fraction = min(area_factor * sum(s * pi r_f^2) / A_o, 1 - min_porosity),
//   porosity = 1 - solid_fraction,
//   permeability   = kozeny_carman(solid_fraction) * factor, number_density = sum(s) / A_o
//   [particles per m^2], and with dt > 0 the solid velocity sum(s v) / sum(s), v = (x -
//   x_prev) / dt [m/s] (zero where no particle reaches the node).
// Node rows are dealt in contiguous bands to `slots` work items (one per thread streams best).
// Each item packs every cell row it touches once, sorted by cell (tent coordinates computed
// once per particle, not once per node, and read contiguously), so a node sums the same
// values in the same order (cells by cj then ci, particles by index) on any space, thread
// count and slot count. `bins` comes from bin_particles on the same positions.
template <class Space, class T>
void deposit_particles(Space s, ParticleViewT<T> p, GridViewT<T> g, CellBinsView bins,
                       DepositParams<T> prm, DepositScratch<T> scratch, index_t slots) {
  const index_t nx = g.nx, ny = g.ny;
  const T dx = g.dx;
  const bool velocity = prm.dt > 0 && g.vsx && g.vsy;
  const T inv_dt = velocity ? T(1) / prm.dt : T(0);
  const index_t capacity = max_cell_row_count(bins);
  slots = std::max<index_t>(1, std::min(slots, ny));
  // Its work is a pass over the particles (packing) and one over the nodes: the serial
  // threshold counts both (at the paper's 11 500 particles on 51^2 nodes it ran serially
  // when it counted the nodes alone).
  if constexpr (std::is_same_v<Space, Threads>)
    s.min_parallel = static_cast<long long>(nx) * ny + p.n >= s.min_parallel ? 0 : slots + 1;
  parallel_for(s, slots, [=](index_t item) {
    const index_t j0 = part_begin(ny, slots, item), j1 = part_begin(ny, slots, item + 1);
    T* values = scratch.values + std::ptrdiff_t{10} * capacity * item;
    index_t* offsets = scratch.offsets + std::ptrdiff_t{2} * nx * item;
    auto below = detail::packed_cell_row(values, capacity, offsets);  // cell row j - 1
    auto above = detail::packed_cell_row(values + 5 * capacity, capacity, offsets + nx);  // j
    if (j0 > 0 && j0 < j1) detail::pack_cell_row(p, g, bins, j0 - 1, velocity, below);
    for (index_t j = j0; j < j1; ++j) {
      if (j <= ny - 2) detail::pack_cell_row(p, g, bins, j, velocity, above);
      for (index_t i = 0; i < nx; ++i) {
        detail::NodeSums<T> sum;
        if (j > 0) {
          if (i > 0) sum.add(below, i - 1, 1, 1, velocity);
          if (i < nx - 1) sum.add(below, i, 0, 1, velocity);
        }
        if (j < ny - 1) {
          if (i > 0) sum.add(above, i - 1, 1, 0, velocity);
          if (i < nx - 1) sum.add(above, i, 0, 0, velocity);
        }
        const index_t o = j * nx + i;
        const T inv_area = T(1) / node_control_area(i, j, nx, ny, dx);
        const T rho = std::min(prm.area_factor * sum.area * inv_area, T(1) - prm.min_porosity);
        g.solid_fraction[o] = rho;
        g.porosity[o] = T(1) - rho;
        T K = kozeny_carman(rho, prm.grain_diameter, prm.cutoff);
        if (prm.permeability_factor) K *= prm.permeability_factor[o];
        g.permeability[o] = K;
        if (g.number_density) g.number_density[o] = sum.count * inv_area;
        if (velocity) {
          g.vsx[o] = sum.count > 0 ? sum.mx * inv_dt / sum.count : T(0);
          g.vsy[o] = sum.count > 0 ? sum.my * inv_dt / sum.count : T(0);
        }
      }
      std::swap(below, above);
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
  const index_t nx = g.nx, ny = g.ny, n = p.n;
  const T dx = g.dx, x0 = g.x0, y0 = g.y0;
  // Blocks of particles, each one vectorised loop (the four nodes' values are gathered; a
  // node with n = 0 is masked, not skipped): the same operations per particle in the same
  // order as one particle at a time. As a loop over single particles GCC left it scalar,
  // four divisions a particle.
  constexpr index_t block = 512;
  const index_t blocks = (n + block - 1) / block;
  if constexpr (std::is_same_v<Space, Threads>)
    s.min_parallel = n >= s.min_parallel ? 0 : blocks + 1;
  parallel_for(s, blocks, [=](index_t b) {
    const T* __restrict x = p.x;
    const T* __restrict y = p.y;
    const T* __restrict nd = g.number_density;
    const T* __restrict grad_x = gx;
    const T* __restrict grad_y = gy;
    T* __restrict fext_x = p.fext_x;
    T* __restrict fext_y = p.fext_y;
    const index_t q1 = std::min(n, (b + 1) * block);
#pragma omp simd
    for (index_t q = b * block; q < q1; ++q) {
      const auto cp = cell_position(x[q], y[q], nx, ny, dx, x0, y0);
      T fx = 0, fy = 0;
      for (index_t dj = 0; dj < 2; ++dj) {
        for (index_t di = 0; di < 2; ++di) {
          const index_t o = (cp.cj + dj) * nx + cp.ci + di;
          const T w = tent_weight(cp.fx, cp.fy, di, dj) / nd[o];
          const bool wet = nd[o] > 0;
          fx = wet ? fx - w * grad_x[o] : fx;
          fy = wet ? fy - w * grad_y[o] : fy;
        }
      }
      fext_x[q] = fx;
      fext_y[q] = fy;
    }
  });
}

}  // namespace hf
