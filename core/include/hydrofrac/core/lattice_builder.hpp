// Builders for the triangular spring lattice of SPEC.md section 2.
#pragma once
#include "hydrofrac/core/bond_store.hpp"
#include "hydrofrac/core/lattice_orientation.hpp"
#include "hydrofrac/core/particle_store.hpp"

namespace hf {

struct LatticeSpec {
  index_t nx = 100;       // particles along x: per row (rows) or columns (columns)
  index_t ny = 0;         // particles along y: rows (rows) or per column (columns)
  real spacing = 1;       // a [m]
  real x0 = 0, y0 = 0;    // reference position of particle (0, 0) [m]
  real stiffness = 1;     // k of every spring [N/m]; eq. 1: k = sqrt(3)/2 * E * l
  real strength = 1e300;  // tensile strength f_c of every spring [N/m] (disorder comes later)
  LatticeOrientation orientation = LatticeOrientation::rows;
};

// As-built position of particle q = j * nx + i of a lattice built from spec [m] (rows, or
// columns, alternate by half a spacing). build_lattice places particles exactly here, so the
// reference state of a run never needs to be stored.
struct LatticePosition {
  real x, y;
};
inline LatticePosition reference_position(const LatticeSpec& s, index_t q) {
  const index_t i = q % s.nx, j = q / s.nx;
  constexpr real h = 0.86602540378443864676;  // sqrt(3)/2
  if (s.orientation == LatticeOrientation::columns)
    return {s.x0 + i * s.spacing * h, s.y0 + j * s.spacing + ((i & 1) ? 0.5 * s.spacing : 0.0)};
  return {s.x0 + i * s.spacing + ((j & 1) ? 0.5 * s.spacing : 0.0), s.y0 + j * s.spacing * h};
}

struct Lattice {
  ParticleStore particles;
  BondStore bonds;
  LatticeSpec spec;
  real width = 0, height = 0;  // the box the lattice was built for [m]
};

// Particle (i, j), i in [0, nx), j in [0, ny), is particle index j*nx + i, radius and
// fluid radius a/2, rest length of every bond a. The outer ring (i = 0, nx-1, j = 0, ny-1)
// is flagged particle_boundary.
// rows:    x = x0 + i*a + (j odd ? a/2 : 0),   y = y0 + j*a*sqrt(3)/2. Bonds join each
//          particle to (i+1, j) and to the two neighbours in row j+1 (even j: (i-1, j+1),
//          (i, j+1); odd j: (i, j+1), (i+1, j+1)), in that order: ny(nx-1) + (ny-1)(2nx-1).
// columns: x = x0 + i*a*sqrt(3)/2,   y = y0 + j*a + (i odd ? a/2 : 0). Bonds join each
//          particle to (i, j+1) and to the two neighbours in column i+1 (even i: (i+1, j-1),
//          (i+1, j); odd i: (i+1, j), (i+1, j+1)), in that order: nx(ny-1) + (nx-1)(2ny-1).
Lattice build_lattice(const LatticeSpec& spec);

// Particles along x and y of the lattice of spacing a = W / nx in a W x H box:
// rows: nx by round(H / (a*sqrt(3)/2)); columns: round(W / (a*sqrt(3)/2)) by round(H / a).
struct LatticeCounts {
  index_t nx, ny;
};
LatticeCounts lattice_counts(index_t nx, real width, real height,
                             LatticeOrientation orientation = LatticeOrientation::rows);

// The paper's lattice in a W x H box at spacing a = W / nx, centred in the box.
// rows: ny = round(H / (a*sqrt(3)/2)) rows (nx = 100 in a square box: 115 rows, 11 500
// particles); even rows start at a/4, odd rows at 3a/4, and the rows are centred
// vertically. The pattern is (nx + 1/2)*a wide, so discs stick out of [0, W] by a/4 on
// each side; walls that must not preload the lattice start at its extents (lattice_extent).
// columns: the same turned by 90 deg: round(W / (a*sqrt(3)/2)) columns of round(H / a)
// particles (nx = 100 in a square box: 115 columns of 100, 11 500 particles), centred
// horizontally, the pattern (ny + 1/2)*a tall and centred vertically.
Lattice lattice_in_box(index_t nx, real width, real height, real stiffness = 1,
                       real strength = 1e300,
                       LatticeOrientation orientation = LatticeOrientation::rows);

struct Extent {
  real xmin, xmax, ymin, ymax;  // bounding box of the discs (centre -/+ radius) [m]
};
Extent lattice_extent(const ParticleStore& p);

// Rows (or columns) that fit height (or width) H at spacing a: round(H / (a*sqrt(3)/2)).
index_t rows_for_height(real height, real spacing);

}  // namespace hf
