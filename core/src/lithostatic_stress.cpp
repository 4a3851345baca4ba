#include "hydrofrac/core/lithostatic_stress.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hydrofrac/core/elastic_constants.hpp"
#include "hydrofrac/core/lattice_builder.hpp"

namespace hf {

LithostaticMeasure measure_lithostatic(const std::vector<real>& x, const std::vector<real>& y,
                                       const StressField& st, const LithostaticProfile& at) {
  LithostaticMeasure m;
  real ratio_sum = 0;
  for (std::size_t q = 0; q < x.size(); ++q) {
    if (x[q] < at.left || x[q] > at.right || y[q] < at.bottom || y[q] > at.top) continue;
    const real z = at.surface_depth + (at.surface_y - y[q]);
    const real sv = -st.syy[q], sh = -st.sxx[q];  // compressive magnitudes [Pa]
    m.worst_sigma_v = std::max(m.worst_sigma_v, std::fabs(sv / (at.rho_eff_g * z) - 1));
    const real ratio = sh / sv;
    m.worst_ratio = std::max(m.worst_ratio, std::fabs(ratio / lattice_poisson_ratio - 1));
    ratio_sum += ratio;
    ++m.n;
  }
  if (m.n > 0) m.mean_ratio = ratio_sum / static_cast<real>(m.n);
  return m;
}

GravityColumnResult settle_gravity_column(const GravityColumnTest& t) {
  LatticeSpec s;
  s.nx = t.nx;
  s.ny = t.ny;
  s.spacing = 1;
  s.stiffness = 1e9;
  Lattice L = build_lattice(s);
  MechanicsParams mp;
  mp.scheme = t.scheme;
  mp.tolerance = t.tolerance;
  mp.max_iterations = t.max_iterations;
  mp.gravity = 9.81;
  mp.solid_density = 2500;
  mp.fluid_density = 1000;
  mp.wall_stiffness = 1e3 * s.stiffness;
  Mechanics m(L.particles, L.bonds, mp);
  m.place_wall_at_extent(WallSide::left);
  m.place_wall_at_extent(WallSide::right);
  m.place_wall_at_extent(WallSide::bottom);
  const std::vector<real> X = L.particles.x, Y = L.particles.y;
  GravityColumnResult r;
  r.relax = m.relax();
  StressField st;
  m.compute_stress(st);
  // Row j is at y = j h; particle (i, j) at x = i (+ 1/2 in odd rows). Each row carries a
  // strip a*h of rock, so the free surface is half a row above the top row.
  const real h = 0.5 * std::numbers::sqrt3;
  LithostaticProfile at;
  at.left = 5.75, at.right = t.nx - 6.25;         // columns 6 .. nx-7
  at.bottom = 5.5 * h, at.top = (t.ny - 10.5) * h;  // rows 6 .. ny-11
  at.surface_y = (t.ny - 1) * h + 0.5 * h;
  at.rho_eff_g = (mp.solid_density - mp.fluid_density) * mp.gravity;
  r.measure = measure_lithostatic(X, Y, st, at);
  return r;
}

}  // namespace hf
