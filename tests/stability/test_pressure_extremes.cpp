// The pressure solver at numerical extremes (SPEC.md §3, §8): the maximum principle of the
// backward-Euler splitting at alpha = D dt / dx^2 from 1e-3 to 1e6 on a heterogeneous
// medium (K contrasts up to 1e-8); Peaceman-Rachford and Rannacher bounded and decaying,
// never NaN, at every alpha; tiny and huge beta and dt; argument checks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "../physics/pressure_fixture.hpp"

namespace {

using namespace hf;
using namespace hftest;

constexpr double dx = 0.01;

// Porosity in [0.1, 0.35], K = k_for(1) * 10^(-decades * u): D_max ~ 1 m^2/s.
PressureGrid medium(index_t nx, index_t ny, double decades, unsigned seed) {
  PressureGrid g(nx, ny, dx);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (index_t n = 0; n < g.size(); ++n) {
    g.porosity[n] = 0.1 + 0.25 * u(rng);
    g.permeability[n] = k_for(1.0, 0.1) * std::pow(10.0, -decades * u(rng));
    g.P[n] = u(rng);
  }
  return g;
}

double alpha_of(double dt) { return 1.0 * dt / (dx * dx); }  // D_max = 1 m^2/s

// 33 x 29, whose y sweep eliminates its lines in the plain Thomas order, and 67 x 63, above
// tridiag_twist_min_unknowns, whose lines are eliminated from both ends.
TEST(PressureExtremes, BackwardEulerSplittingMaximumPrinciple) {
  for (index_t nx : {33, 67})
    for (double decades : {0.0, 3.0, 8.0})
      for (double alpha : {1e-3, 1e-2, 1e-1, 0.5, 1.0, 10.0, 1e2, 1e3, 1e4, 1e6}) {
        const index_t ny = nx == 33 ? 29 : 63;
        SCOPED_TRACE(::testing::Message() << nx << " x " << ny << " alpha " << alpha
                                          << " K decades " << decades);
        PressureGrid g = medium(nx, ny, decades, 11);
        // Initial values in [0, 1]; west 0, east 1, south/north no-flow.
        BoundaryConditions bc;
        bc.west = SideBC::dirichlet(0.0);
        bc.east = SideBC::dirichlet(1.0);
        PressureSolverOptions opt;
        opt.scheme = AdiScheme::backward_euler;
        PressureSolver solver(fluid(), bc, {}, opt);
        const double dt = alpha * dx * dx;
        for (int s = 0; s < 20; ++s) {
          solver.step(g.view(), dt, s * dt);
          const auto [lo, hi] = std::minmax_element(g.P.begin(), g.P.end());
          ASSERT_GE(*lo, -1e-13) << "step " << s;
          ASSERT_LE(*hi, 1.0 + 1e-13) << "step " << s;
        }
      }
}

// M-norm sqrt(sum_free V phi beta v^2) (V: control area) of v = P - h Ly P (or of P when
// h = 0). PR's step is (I - hLy)^-1 S R (I - hLy) with S, R contractions in the M-norm
// (Lx, Ly are M-self-adjoint and negative), so ||(I - hLy) P^n||_M never grows, for any
// alpha and any coefficients, and bounds ||P^n||_M. (||P||_M itself may grow transiently
// by up to ||I - hLy|| ~ alpha when Lx, Ly do not commute.)
double pr_norm(PressureSolver& solver, PressureGrid& g, double h) {
  const PressureCoeffView c = solver.prepare(g.view(), 0.0);
  const index_t nx = g.nx(), ny = g.ny();
  double e = 0;
  for (index_t j = 1; j + 1 < ny; ++j)
    for (index_t i = 1; i + 1 < nx; ++i) {  // free nodes (all sides held at 0)
      const index_t n = g.node(i, j);
      const double ly = c.rc[n] * (c.t_y[n] * (g.P[n + nx] - g.P[n]) -
                                   c.t_y[n - nx] * (g.P[n] - g.P[n - nx]));
      const double v = g.P[n] - h * ly;
      e += g.porosity[n] * v * v;
    }
  return std::sqrt(e);
}

// The bound holds for a state the boundary conditions allow: the sides, held at 0, start at
// 0. (Until 24 December the sides started random, as the interior: the solver sets them to 0
// at the start of the first step, so e0 was taken of another state, and the bound failed
// by 0.1-1.8 % at alpha = 1e6 on every grid tried but the one this test then ran, 33 x 29.)
// 33 x 29 (the y sweep in the plain Thomas order) and 67 x 63 and 130 x 33 (lines eliminated
// from both ends, above tridiag_twist_min_unknowns).
TEST(PressureExtremes, PeacemanRachfordBoundedAndDecayingAtEveryAlpha) {
  const index_t sizes[][2] = {{33, 29}, {67, 63}, {130, 33}};
  for (const auto& [nx, ny] : sizes)
    for (AdiScheme scheme : {AdiScheme::peaceman_rachford, AdiScheme::rannacher})
      for (double decades : {0.0, 3.0, 8.0})
        for (double alpha : {1e-3, 1e-1, 0.5, 1.0, 10.0, 1e3, 1e6}) {
          SCOPED_TRACE(::testing::Message() << nx << " x " << ny << " scheme "
                                            << static_cast<int>(scheme) << " alpha " << alpha
                                            << " K decades " << decades);
          PressureGrid g = medium(nx, ny, decades, 12);
          for (index_t j = 0; j < ny; ++j)
            for (index_t i = 0; i < nx; ++i)
              if (i == 0 || j == 0 || i == nx - 1 || j == ny - 1) g.P[g.node(i, j)] = 0;
          const BoundaryConditions bc{SideBC::dirichlet(0), SideBC::dirichlet(0),
                                      SideBC::dirichlet(0), SideBC::dirichlet(0)};
          PressureSolverOptions opt;
          opt.scheme = scheme;
          PressureSolver solver(fluid(), bc, {}, opt);
          const double dt = alpha * dx * dx, h = 0.5 * dt;
          const int first_pr = scheme == AdiScheme::rannacher ? opt.rannacher_steps : 0;
          double e0 = 0, prev = 0, peak = 0;
          for (int s = 0; s < 60; ++s) {
            if (s == first_pr) e0 = prev = pr_norm(solver, g, h);
            solver.step(g.view(), dt, s * dt);
            for (double p : g.P) {
              ASSERT_TRUE(std::isfinite(p)) << "step " << s;
              peak = std::max(peak, std::abs(p));
            }
            if (s < first_pr) continue;
            const double e = pr_norm(solver, g, h);
            ASSERT_LE(e, prev * (1 + 1e-9)) << "||(I - h Ly) P||_M grew at step " << s;
            ASSERT_LE(pr_norm(solver, g, 0.0), e0 * (1 + 1e-9)) << "||P||_M above its bound";
            prev = e;
          }
          std::printf("  %d x %d scheme %d alpha %.0e decades %.0f: peak |P| %.3g, norm ratio"
                      " %.3g\n", nx, ny, static_cast<int>(scheme), alpha, decades, peak, prev / e0);
          EXPECT_LT(prev, e0) << "no decay";
          if (scheme == AdiScheme::rannacher) { EXPECT_LE(peak, 1.0 + 1e-9); }
        }
}

TEST(PressureExtremes, TinyAndHugeBetaAndDt) {
  for (double beta : {1e-20, 4.5e-10, 1e-6})
    for (double dt : {1e-12, 1.0, 1e12}) {
      SCOPED_TRACE(::testing::Message() << "beta " << beta << " dt " << dt);
      PressureGrid g = medium(17, 15, 3.0, 13);
      BoundaryConditions bc;
      bc.south = SideBC::dirichlet(1.0);
      FluidParams f = fluid();
      f.beta = beta;
      Sources src;
      src.injection.push_back({0.08, 0.07, 0.0, 1e-12});
      for (AdiScheme scheme : {AdiScheme::backward_euler, AdiScheme::rannacher}) {
        PressureGrid h = g;
        PressureSolverOptions opt;
        opt.scheme = scheme;
        PressureSolver solver(f, bc, src, opt);
        for (int s = 0; s < 5; ++s) solver.step(h.view(), dt, s * dt);
        for (double p : h.P) ASSERT_TRUE(std::isfinite(p));
        // Outside the source node the values stay within the initial and boundary range,
        // up to the injected rise.
        const double rise = 5 * dt * 1e-12 / (0.1 * beta * 0.01 * 0.01);
        for (double p : h.P) ASSERT_GE(p, -1e-9);
        if (scheme == AdiScheme::backward_euler) {
          for (double p : h.P) ASSERT_LE(p, 1.0 + rise + 1e-9);
        }
      }
    }
}

TEST(PressureExtremes, ClearDiagnosisOfBadInput) {
  FluidParams f = fluid();
  f.mu = 0;
  EXPECT_THROW(PressureSolver(f, {}, {}, {}), std::invalid_argument);
  f = fluid();
  f.beta = -1;
  EXPECT_THROW(PressureSolver(f, {}, {}, {}), std::invalid_argument);
  PressureSolverOptions opt;
  opt.substeps = 0;
  EXPECT_THROW(PressureSolver(fluid(), {}, {}, opt), std::invalid_argument);

  PressureGrid g = medium(9, 9, 0.0, 1);
  PressureSolver ok(fluid(), {}, {}, {});
  EXPECT_THROW(ok.step(g.view(), 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(ok.step(g.view(), std::nan(""), 0.0), std::invalid_argument);
  g.porosity[5] = 0;
  try {
    ok.step(g.view(), 1.0, 0.0);
    ADD_FAILURE() << "zero porosity accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("porosity"), std::string::npos) << e.what();
  }
  g.porosity[5] = 0.2;
  g.permeability[3] = -1;
  EXPECT_THROW(ok.step(g.view(), 1.0, 0.0), std::invalid_argument);
  g.permeability[3] = 1e-15;
  g.P[2] = std::nan("");
  EXPECT_THROW(ok.step(g.view(), 1.0, 0.0), std::invalid_argument);

  Sources outside;
  outside.injection.push_back({5.0, 0.0, 0.0, 1.0});
  PressureSolver bad_src(fluid(), {}, outside, {});
  PressureGrid h = medium(9, 9, 0.0, 1);
  EXPECT_THROW(bad_src.step(h.view(), 1.0, 0.0), std::invalid_argument);
}

}  // namespace
