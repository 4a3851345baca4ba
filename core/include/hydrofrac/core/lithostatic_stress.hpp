// The lithostatic state under gravity (SPEC.md sections 2 and 8), measured: with fixed
// sides and bottom the lattice is in uniaxial strain, so the vertical stress carries the
// buoyant weight above, sigma_v = rho_eff g z (rho_eff = rho_s - rho_f [kg/m^3], z the
// depth [m]), and the horizontal one is sigma_h = nu_2D sigma_v = sigma_v / 3 (2D Hooke
// with eps_h = 0; the same as nu/(1-nu) of plane strain with nu_3D = 1/4, not the 1/2 of a
// 3D nu = 1/3 solid). Used by tests/physics and by `hydrofrac study` (group lithostatic).
#pragma once
#include <cstddef>
#include <vector>

#include "hydrofrac/core/mechanics.hpp"

namespace hf {

// Where and against what the profile is measured.
struct LithostaticProfile {
  real left = 0, right = 0, bottom = 0, top = 0;  // measured particles lie inside [m]
  real surface_y = 0;      // y of the free surface [m]
  real surface_depth = 0;  // depth of that surface [m] (an overburden above the box)
  real rho_eff_g = 0;      // (rho_s - rho_f) g [Pa/m]
};

struct LithostaticMeasure {
  real worst_sigma_v = 0;  // max |sigma_v / (rho_eff g z) - 1| over the measured particles
  real mean_ratio = 0;     // mean sigma_h / sigma_v (exact: 1/3)
  real worst_ratio = 0;    // max |(sigma_h / sigma_v) / (1/3) - 1|
  std::size_t n = 0;       // particles measured
};

// sigma_v = -syy, sigma_h = -sxx (compressive magnitudes) of the particles at (x, y).
LithostaticMeasure measure_lithostatic(const std::vector<real>& x, const std::vector<real>& y,
                                       const StressField& stress, const LithostaticProfile& at);

// A column of nx x ny particles (a = 1 m, k = 1e9 N/m, rho_s = 2500, rho_f = 1000 kg/m^3,
// g = 9.81 m/s^2) between stiff walls (k_w = 1e3 k) at the sides and the bottom, free top,
// relaxed once under gravity; measured 6 rows/columns from the walls and 10 rows (8.7 a)
// below the free surface, at the reference positions.
struct GravityColumnTest {
  index_t nx = 40, ny = 60;
  RelaxScheme scheme = RelaxScheme::cg;
  real tolerance = 1e-11;          // max |F| / (k a)
  index_t max_iterations = 50000;
};

struct GravityColumnResult {
  LithostaticMeasure measure;
  RelaxReport relax;  // cost and convergence of the relaxation
};

GravityColumnResult settle_gravity_column(const GravityColumnTest& t);

}  // namespace hf
