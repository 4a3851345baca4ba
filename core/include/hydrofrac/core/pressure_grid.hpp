// Owner of the square pressure grid (nodes row-major, i fastest) and its builder.
#pragma once
#include <vector>

#include "hydrofrac/core/staggered_vector.hpp"
#include "hydrofrac/kernels/views.hpp"

namespace hf {

class PressureGrid {
 public:
  PressureGrid() = default;
  // nx * ny nodes at spacing dx, node (0, 0) at (x0, y0); all fields zero.
  PressureGrid(index_t nx, index_t ny, real dx, real x0 = 0, real y0 = 0);

  index_t nx() const { return nx_; }
  index_t ny() const { return ny_; }
  index_t size() const { return nx_ * ny_; }
  real spacing() const { return dx_; }
  real x0() const { return x0_; }
  real y0() const { return y0_; }
  index_t node(index_t i, index_t j) const { return j * nx_ + i; }

  GridView view();

  // Staggered (staggered_vector.hpp): the pressure kernels stream these side by side.
  staggered_vector<real> P, porosity, permeability, solid_fraction, vsx, vsy, number_density;

 private:
  index_t nx_ = 0, ny_ = 0;
  real dx_ = 0, x0_ = 0, y0_ = 0;
};

// The grid covering the box [0, width] x [0, height] with spacing ratio * a (the paper:
// ratio 2). The number of cells along x is round(width / (ratio * a)) and sets the
// spacing exactly: dx = width / cells_x; the cells along y are round(height / dx).
// Throws std::invalid_argument if the grid would be finer than the lattice (ratio < 1),
// or has fewer than 2 x 2 nodes.
PressureGrid build_grid(real width, real height, real lattice_spacing, real ratio);

}  // namespace hf
