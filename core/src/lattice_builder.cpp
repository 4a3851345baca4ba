#include "hydrofrac/core/lattice_builder.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hf {

namespace {
constexpr real half_sqrt3 = 0.86602540378443864676;
}

index_t rows_for_height(real height, real spacing) {
  return static_cast<index_t>(std::lround(height / (spacing * half_sqrt3)));
}

Lattice build_lattice(const LatticeSpec& spec) {
  if (spec.nx < 2 || spec.ny < 2)
    throw std::invalid_argument("build_lattice: need at least 2 particles along x and along y");
  if (!(spec.spacing > 0)) throw std::invalid_argument("build_lattice: spacing must be positive");
  if (!(spec.stiffness > 0)) throw std::invalid_argument("build_lattice: stiffness must be positive");
  if (!(spec.strength > 0)) throw std::invalid_argument("build_lattice: strength must be positive");
  const long long total = static_cast<long long>(spec.nx) * spec.ny;
  if (total > std::numeric_limits<index_t>::max() / 4)
    throw std::invalid_argument("build_lattice: too many particles for 32-bit indices");

  Lattice L;
  L.spec = spec;
  const index_t nx = spec.nx, ny = spec.ny;
  const real a = spec.spacing;
  auto& p = L.particles;
  p.resize(nx * ny);
  for (index_t j = 0; j < ny; ++j) {
    for (index_t i = 0; i < nx; ++i) {
      const index_t q = j * nx + i;
      const LatticePosition r = reference_position(spec, q);
      p.x[q] = r.x;
      p.y[q] = r.y;
      p.x_prev[q] = p.x[q];
      p.y_prev[q] = p.y[q];
      p.radius[q] = p.fluid_radius[q] = 0.5 * a;
      if (i == 0 || i == nx - 1 || j == 0 || j == ny - 1) p.flags[q] |= particle_boundary;
    }
  }
  auto& b = L.bonds;
  const bool columns = spec.orientation == LatticeOrientation::columns;
  const std::size_t nb = columns ? static_cast<std::size_t>(nx) * (ny - 1) +
                                       static_cast<std::size_t>(nx - 1) * (2 * ny - 1)
                                 : static_cast<std::size_t>(ny) * (nx - 1) +
                                       static_cast<std::size_t>(ny - 1) * (2 * nx - 1);
  for (auto* v : {&b.rest, &b.k}) v->reserve(nb);
  b.strength.reserve(nb);
  b.i.reserve(nb);
  b.j.reserve(nb);
  b.broken.reserve(nb);
  auto bond = [&](index_t q, index_t r) { b.add(q, r, a, spec.stiffness, spec.strength); };
  for (index_t j = 0; j < ny; ++j) {
    for (index_t i = 0; i < nx; ++i) {
      const index_t q = j * nx + i;
      if (columns) {
        if (j + 1 < ny) bond(q, q + nx);  // (i, j+1)
        if (i + 1 < nx) {
          const index_t right = q + 1;  // (i+1, j)
          if (i & 1) {
            bond(q, right);
            if (j + 1 < ny) bond(q, right + nx);
          } else {
            if (j > 0) bond(q, right - nx);
            bond(q, right);
          }
        }
        continue;
      }
      if (i + 1 < nx) bond(q, q + 1);
      if (j + 1 < ny) {
        const index_t up = q + nx;  // (i, j+1)
        if (j & 1) {
          bond(q, up);
          if (i + 1 < nx) bond(q, up + 1);
        } else {
          if (i > 0) bond(q, up - 1);
          bond(q, up);
        }
      }
    }
  }
  b.build_incidence(p.size());
  return L;
}

LatticeCounts lattice_counts(index_t nx, real width, real height, LatticeOrientation orientation) {
  const real a = width / nx;
  if (orientation == LatticeOrientation::columns)
    return {rows_for_height(width, a), static_cast<index_t>(std::lround(height / a))};
  return {nx, rows_for_height(height, a)};
}

Lattice lattice_in_box(index_t nx, real width, real height, real stiffness, real strength,
                       LatticeOrientation orientation) {
  if (nx < 2) throw std::invalid_argument("lattice_in_box: need at least 2 particles per row");
  if (!(width > 0) || !(height > 0))
    throw std::invalid_argument("lattice_in_box: box width and height must be positive");
  LatticeSpec s;
  s.orientation = orientation;
  s.spacing = width / nx;
  const LatticeCounts n = lattice_counts(nx, width, height, orientation);
  s.nx = n.nx;
  s.ny = n.ny;
  if (orientation == LatticeOrientation::columns) {
    s.x0 = 0.5 * (width - (s.nx - 1) * s.spacing * half_sqrt3);
    s.y0 = 0.5 * (height - (s.ny - 0.5) * s.spacing);
  } else {
    s.x0 = 0.25 * s.spacing;
    s.y0 = 0.5 * (height - (s.ny - 1) * s.spacing * half_sqrt3);
  }
  s.stiffness = stiffness;
  s.strength = strength;
  Lattice L = build_lattice(s);
  L.width = width;
  L.height = height;
  return L;
}

Extent lattice_extent(const ParticleStore& p) {
  Extent e{std::numeric_limits<real>::max(), std::numeric_limits<real>::lowest(),
           std::numeric_limits<real>::max(), std::numeric_limits<real>::lowest()};
  for (index_t q = 0; q < p.size(); ++q) {
    e.xmin = std::min(e.xmin, p.x[q] - p.radius[q]);
    e.xmax = std::max(e.xmax, p.x[q] + p.radius[q]);
    e.ymin = std::min(e.ymin, p.y[q] - p.radius[q]);
    e.ymax = std::max(e.ymax, p.y[q] + p.radius[q]);
  }
  return e;
}

}  // namespace hf
