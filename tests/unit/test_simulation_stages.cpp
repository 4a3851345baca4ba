// A scene runs and allocates only what its physics needs (SPEC.md section 5): no grid,
// coupling or pressure solver for a dry lattice, no body force without gravity, and a
// frozen lattice (relaxation off) that never moves.
#include <gtest/gtest.h>

#include <cmath>

#include "hydrofrac/core/scene/scene_io.hpp"
#include "hydrofrac/core/simulation.hpp"

namespace {

using namespace hf;

Scene small(const std::string& extra) {
  return parse_scene_string("[lattice]\nnx = 20\nwidth = 200.0\nheight = 200.0\n"
                            "[time]\nsteps = 3\n" + extra,
                            "stages.toml");
}

TEST(SimulationStages, DryLatticeHasNoGridNoCouplingNoSolver) {
  Simulation sim(small(""));
  EXPECT_FALSE(sim.has_fluid());
  EXPECT_EQ(sim.grid(), nullptr);
  EXPECT_EQ(sim.coupling(), nullptr);
  EXPECT_EQ(sim.pressure_solver(), nullptr);
  EXPECT_EQ(sim.coupling_strength(), 0.0);
  const BodyForce f = sim.mechanics().body_force();
  EXPECT_EQ(f.fx, 0.0);
  EXPECT_EQ(f.fy, 0.0);
  for (int n = 0; n < 3; ++n) sim.step();
  for (real v : sim.particles().fext_x) EXPECT_EQ(v, 0.0);  // no seepage pass ran
}

TEST(SimulationStages, FluidAddsTheGridAndGravityTheBodyForce) {
  Simulation sim(small("[fluid]\n[gravity]\n"));
  ASSERT_TRUE(sim.has_fluid());
  EXPECT_EQ(sim.grid()->nx(), 11);  // 200 m / (2 * 10 m) cells + 1
  EXPECT_NE(sim.pressure_solver(), nullptr);
  EXPECT_LT(sim.mechanics().body_force().fy, 0.0);  // downwards, buoyant
  // rho_eff g A l with A = sqrt(3)/2 a^2 and rho_eff = 2500 - 1000.
  EXPECT_NEAR(sim.mechanics().body_force().fy, -1500 * 9.81 * 0.8660254037844386 * 100.0, 1e-6);
}

TEST(SimulationStages, FrozenLatticeNeverMoves) {
  Simulation sim(small("[relaxation]\nenabled = false\n[fluid]\n[[source]]\nx = 100.0\ny = 100.0\n"
                       "rate = 100.0\n"));
  const std::vector<real> x0 = sim.particles().x;
  for (int n = 0; n < 3; ++n) sim.step();
  EXPECT_EQ(sim.particles().x, x0);
  EXPECT_GT(*std::max_element(sim.grid()->P.begin(), sim.grid()->P.end()), 0.0);
}

// loading.flush_sides: the staggered rows alternately end a/2 short of the lattice's x
// extent; with the option every interior row's edge particles reach the side walls
// (wall-contact radius r + a/2), without it only every other row does.
TEST(SimulationStages, FlushSidesMakesEveryRowTouchTheSideWalls) {
  for (bool flush : {false, true}) {
    SCOPED_TRACE(flush ? "flush" : "staggered");
    Simulation sim(small(flush ? "[loading]\nflush_sides = true\n" : ""));
    const auto& p = sim.particles();
    const Walls w = sim.mechanics().walls();
    const index_t nx = 20, ny = p.size() / nx;
    ASSERT_EQ(nx * ny, p.size());
    int touching = 0, rows = 0;
    for (index_t j = 1; j + 1 < ny; ++j) {
      const index_t first = j * nx, last = first + nx - 1;
      const bool l = std::abs((p.x[first] - p.radius[first]) - w.left) < 1e-9;
      const bool r = std::abs((p.x[last] + p.radius[last]) - w.right) < 1e-9;
      if (flush) {
        EXPECT_TRUE(l && r) << "row " << j;
      } else {
        EXPECT_NE(l, r) << "row " << j;  // staggered: each row touches one side only
      }
      touching += l && r;
      ++rows;
      EXPECT_DOUBLE_EQ(p.fluid_radius[first], 5.0);  // the fluid radius stays a/2
      EXPECT_DOUBLE_EQ(p.fluid_radius[last], 5.0);
    }
    EXPECT_EQ(touching, flush ? rows : 0);
    // The top and bottom rows keep r = a/2: the walls there stay where they were.
    for (index_t q = 0; q < nx; ++q) {
      EXPECT_DOUBLE_EQ(p.radius[q], 5.0);
      EXPECT_DOUBLE_EQ(p.radius[(ny - 1) * nx + q], 5.0);
    }
  }
}

// loading.confining_stress: the lattice starts shrunk by eps0 = (2/3) sigma / E about the
// box centre and the walls, started further in by their penalty overlap, hold it there:
// after the first relaxation the interior carries sigma_xx = sigma_yy = -sigma (isotropic,
// no shear) and the walls do not move. (Walls at the shrunk extent would let this 20-wide
// lattice expand and lose 3/nx = 15 % of the stress: measured -12.7 MPa.)
TEST(SimulationStages, ConfiningStressStartsTheLatticeUnderIsotropicCompression) {
  const real sigma = 1.5e7;
  Simulation sim(small("[loading]\nflush_sides = true\n"
                       "confining_stress = 1.5e7\n"));
  const Walls w0 = sim.mechanics().walls();
  // Shrunk: every particle is (1 - eps0) as far from the centre as without confinement.
  Simulation free(small("[loading]\nflush_sides = true\n"));
  const real eps0 = (2.0 / 3.0) * sigma / 1e10;
  const Walls wf = free.mechanics().walls();  // at the unconfined extent: its centre
  const real cx = 0.5 * (wf.left + wf.right), cy = 0.5 * (wf.bottom + wf.top);
  for (index_t q = 0; q < free.particles().size(); ++q) {
    EXPECT_NEAR(sim.particles().x[q] - cx, (1 - eps0) * (free.particles().x[q] - cx), 1e-9);
    EXPECT_NEAR(sim.particles().y[q] - cy, (1 - eps0) * (free.particles().y[q] - cy), 1e-9);
  }
  sim.step();
  const Walls w1 = sim.mechanics().walls();
  EXPECT_EQ(w1.left, w0.left);
  EXPECT_EQ(w1.top, w0.top);
  const StressField st = sim.stress();
  const auto& p = sim.particles();
  real sxx = 0, syy = 0, sxy = 0;
  int n = 0;
  for (index_t q = 0; q < p.size(); ++q)
    if (std::abs(p.x[q] - 100) < 60 && std::abs(p.y[q] - 100) < 60) {
      sxx += st.sxx[q], syy += st.syy[q], sxy += st.sxy[q];
      ++n;
    }
  ASSERT_GT(n, 50);
  EXPECT_NEAR(sxx / n, -sigma, 0.02 * sigma);
  EXPECT_NEAR(syy / n, -sigma, 0.02 * sigma);
  EXPECT_NEAR(sxy / n, 0.0, 0.01 * sigma);
}

// In the columns lattice the sides are straight (every column end row touches them) and the
// staggered edges are the bottom and top: flush_sides makes every interior column's end
// particles reach the bottom and top walls instead; the first and last columns keep r = a/2.
TEST(SimulationStages, FlushSidesInTheColumnsLatticeMakesEveryColumnTouchBottomAndTop) {
  for (bool flush : {false, true}) {
    SCOPED_TRACE(flush ? "flush" : "staggered");
    Simulation sim(parse_scene_string(
        std::string("[lattice]\nnx = 20\nwidth = 200.0\nheight = 200.0\norientation = \"columns\"\n"
                    "[time]\nsteps = 3\n") +
            (flush ? "[loading]\nflush_sides = true\n" : ""),
        "stages.toml"));
    const auto& p = sim.particles();
    const Walls w = sim.mechanics().walls();
    const index_t nx = 23, ny = 20;  // round(200 / (10 sqrt(3)/2)) columns of 200 / 10
    ASSERT_EQ(nx * ny, p.size());
    for (index_t j = 0; j < ny; ++j) {  // straight sides: all touch, with or without
      EXPECT_NEAR(p.x[j * nx] - p.radius[j * nx], w.left, 1e-9) << j;
      EXPECT_NEAR(p.x[j * nx + nx - 1] + p.radius[j * nx + nx - 1], w.right, 1e-9) << j;
    }
    int touching = 0, columns = 0;
    for (index_t i = 1; i + 1 < nx; ++i) {
      const index_t first = i, last = (ny - 1) * nx + i;
      const bool b = std::abs((p.y[first] - p.radius[first]) - w.bottom) < 1e-9;
      const bool t = std::abs((p.y[last] + p.radius[last]) - w.top) < 1e-9;
      if (flush) EXPECT_TRUE(b && t) << "column " << i;
      else EXPECT_NE(b, t) << "column " << i;  // staggered: each column touches one end only
      touching += b && t;
      ++columns;
      EXPECT_DOUBLE_EQ(p.fluid_radius[first], 5.0);
      EXPECT_DOUBLE_EQ(p.fluid_radius[last], 5.0);
    }
    EXPECT_EQ(touching, flush ? columns : 0);
    for (index_t j = 0; j < ny; ++j) {
      EXPECT_DOUBLE_EQ(p.radius[j * nx], 5.0);
      EXPECT_DOUBLE_EQ(p.radius[j * nx + nx - 1], 5.0);
    }
  }
}

}  // namespace
