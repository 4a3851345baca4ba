// Gravity settling through the real Simulation (SPEC.md sections 2 and 8): the built-in
// gravity-extension scene (box top at 500 m depth, rho_s = 2500, rho_f = 1000 kg/m^3, fixed
// side walls, the overburden of the rock above the box applied as a servo top wall) settles
// to the lithostatic state sigma_v = rho_eff g depth with sigma_h / sigma_v = nu_2D = 1/3.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "hydrofrac/core/elastic_constants.hpp"
#include "hydrofrac/core/lithostatic_stress.hpp"
#include "hydrofrac/core/scene/scene_io.hpp"
#include "hydrofrac/core/simulation.hpp"

namespace {

using namespace hf;

TEST(GravitySettling, OverburdenAndBodyForceGiveLithostaticStress) {
  Scene sc = load_scene("gravity-extension");
  sc.relaxation.scheme = RelaxationScheme::cg;
  Simulation sim(sc);
  sim.settle();
  const real rho_eff = sc.gravity.rho_s - sc.fluid.rho_f;
  const real g = sc.gravity.g, depth = sc.lattice.depth;
  const Walls w = sim.mechanics().walls();
  // The top wall carries the overburden rho_eff g depth over the box width.
  const real top_force = sim.mechanics().wall_force(WallSide::top);
  const real width = w.right - w.left;
  EXPECT_NEAR(top_force / width, rho_eff * g * depth, 0.01 * rho_eff * g * depth);

  const real a = sc.lattice.width / sc.lattice.nx;
  LithostaticProfile at;  // the depth of a particle is depth + (top - y)
  at.left = w.left + 6 * a, at.right = w.right - 6 * a;
  at.bottom = w.bottom + 6 * a, at.top = w.top - 3 * a;
  at.surface_y = w.top;
  at.surface_depth = depth;
  at.rho_eff_g = rho_eff * g;
  const auto& p = sim.particles();
  const LithostaticMeasure m = measure_lithostatic(p.x, p.y, sim.stress(), at);
  const real worst_v = m.worst_sigma_v;
  ASSERT_GT(m.n, 5000u);
  EXPECT_LT(worst_v, 0.02) << "sigma_v = rho_eff g depth within 2 % everywhere inside";
  std::printf("settled: worst |sigma_v / (rho_eff g z) - 1| = %.4f, mean sigma_h / sigma_v = %.4f, "
              "top wall %.4g Pa (overburden %.4g Pa)\n",
              worst_v, m.mean_ratio, top_force / width, rho_eff * g * depth);
  // nu_2D = 1/3 (not the plane-strain 1/2); the elastic side walls give way by ~1 mm, which
  // lowers sigma_h by ~4 %.
  EXPECT_NEAR(m.mean_ratio, lattice_poisson_ratio, 0.05 / 3) << "sigma_h / sigma_v with fixed sides";
}

}  // namespace
