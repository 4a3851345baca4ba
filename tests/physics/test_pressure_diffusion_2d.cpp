// 2D checks of the ADI solver of eq. (9): a Gaussian pulse against its exact solution with
// the same error along x and along y; steady flow through a seal (layers of different K)
// against series resistance (conservative operator) and the straight line of the legacy
// node-K operator; the ADI splitting against the fully implicit Eigen reference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "hydrofrac/core/pressure_reference.hpp"
#include "pressure_fixture.hpp"

namespace {

using namespace hf;
using namespace hftest;

double gaussian(double x, double y, double t, double D, double t0) {
  return t0 / (t0 + t) * std::exp(-(x * x + y * y) / (4 * D * (t0 + t)));
}

struct PulseErrors {
  double along_x, along_y, field, asym;
};

// Pulse centred in [-2, 2]^2, P = 0 held on all sides (exact value there ~1e-15).
PulseErrors run_pulse(index_t N, int steps, AdiScheme scheme, bool implicit_cn = false) {
  const double D = 1.0, t0 = 0.01, t_end = 0.02, dx = 4.0 / N;
  PressureGrid g = uniform_grid(N + 1, N + 1, dx, D, -2.0, -2.0);
  for (index_t j = 0; j <= N; ++j)
    for (index_t i = 0; i <= N; ++i) g.P[g.node(i, j)] = gaussian(-2 + i * dx, -2 + j * dx, 0, D, t0);
  BoundaryConditions bc{SideBC::dirichlet(0), SideBC::dirichlet(0), SideBC::dirichlet(0),
                        SideBC::dirichlet(0)};
  PressureSolverOptions opt;
  opt.scheme = scheme;
  PressureSolver solver(fluid(), bc, {}, opt);
  const double dt = t_end / steps;
  for (int s = 0; s < steps; ++s) {
    if (implicit_cn)
      implicit_pressure_step(solver, g.view(), dt, s * dt, 0.5);
    else
      solver.step(g.view(), dt, s * dt);
  }
  PulseErrors e{0, 0, 0, 0};
  const index_t c = N / 2;
  for (index_t k = 0; k <= N; ++k) {
    const double ex = gaussian(-2 + k * dx, 0, t_end, D, t0);
    e.along_x = std::max(e.along_x, std::abs(g.P[g.node(k, c)] - ex));
    e.along_y = std::max(e.along_y, std::abs(g.P[g.node(c, k)] - ex));
  }
  for (index_t j = 0; j <= N; ++j)
    for (index_t i = 0; i <= N; ++i) {
      e.field = std::max(e.field, std::abs(g.P[g.node(i, j)] -
                                           gaussian(-2 + i * dx, -2 + j * dx, t_end, D, t0)));
      e.asym = std::max(e.asym, std::abs(g.P[g.node(i, j)] - g.P[g.node(j, i)]));
    }
  return e;
}

TEST(PressureDiffusion2D, GaussianPulseEqualErrorAlongXAndY) {
  for (AdiScheme s : {AdiScheme::peaceman_rachford, AdiScheme::rannacher, AdiScheme::backward_euler}) {
    const PulseErrors e = run_pulse(160, 40, s);
    std::printf("  scheme %d: err x %.3e y %.3e field %.3e asym %.3e\n", static_cast<int>(s),
                e.along_x, e.along_y, e.field, e.asym);
    EXPECT_NEAR(e.along_x, e.along_y, 1e-6 * e.along_x);
    EXPECT_LT(e.asym, 1e-12);
    EXPECT_LT(e.field, s == AdiScheme::backward_euler ? 3e-2 : 3e-3);
  }
}

TEST(PressureDiffusion2D, GaussianPulseSecondOrderWithDtProportionalToDx) {
  const PulseErrors a = run_pulse(80, 20, AdiScheme::peaceman_rachford);
  const PulseErrors b = run_pulse(160, 40, AdiScheme::peaceman_rachford);
  const double p = observed_order(a.field, b.field);
  std::printf("  2D order (dx, dt halved): %.3f (%.3e -> %.3e)\n", p, a.field, b.field);
  EXPECT_GE(p, 1.8);
}

TEST(PressureDiffusion2D, AdiMatchesCrankNicolsonReferenceToSplittingOrder) {
  // Same dt: ADI (PR) and implicit CN differ by the O(dt^2) splitting term only.
  const PulseErrors adi = run_pulse(80, 20, AdiScheme::peaceman_rachford);
  const PulseErrors cn = run_pulse(80, 20, AdiScheme::peaceman_rachford, true);
  std::printf("  PR field err %.3e, CN field err %.3e\n", adi.field, cn.field);
  EXPECT_LT(cn.field, 3e-3);
  EXPECT_NEAR(adi.field, cn.field, 0.5 * cn.field);
}

// Steady state along y through a seal y in [0.2, 0.3] H: south P0, north 0, x no-flow.
struct SealResult {
  double max_dev_series, max_dev_line;
};

SealResult run_seal(DiffusionOperator op, double contrast) {
  const index_t N = 100;
  const double H = 1.0, dx = H / N, P0 = 1e5, k1 = k_for(1.0);
  PressureGrid g = uniform_grid(3, N + 1, dx, 1.0);
  const index_t j1 = 20, j2 = 30;
  const double k2 = k1 * contrast;
  for (index_t j = 0; j <= N; ++j)
    for (index_t i = 0; i < 3; ++i) g.permeability[g.node(i, j)] = (j >= j1 && j <= j2) ? k2 : k1;
  BoundaryConditions bc;
  bc.south = SideBC::dirichlet(P0);
  bc.north = SideBC::dirichlet(0);
  PressureSolverOptions opt;
  opt.scheme = AdiScheme::backward_euler;
  opt.op = op;
  PressureSolver solver(fluid(), bc, {}, opt);
  for (int s = 0; s < 200; ++s) solver.step(g.view(), 1e6, s * 1e6);  // alpha ~ 1e10
  // Series resistance: R = sum thickness / K. The seal nodes j1..j2 own the control
  // volumes [y_j1 - dx/2, y_j2 + dx/2]: that is the layer the grid represents.
  const double y1 = (j1 - 0.5) * dx, y2 = (j2 + 0.5) * dx;
  const double R = y1 / k1 + (y2 - y1) / k2 + (H - y2) / k1;
  SealResult r{0, 0};
  for (index_t j = 0; j <= N; ++j) {
    const double y = j * dx;
    const double r_below = y <= y1 ? y / k1 : y <= y2 ? y1 / k1 + (y - y1) / k2 : y1 / k1 + (y2 - y1) / k2 + (y - y2) / k1;
    const double series = P0 * (1 - r_below / R);
    const double line = P0 * (1 - y / H);
    for (index_t i = 0; i < 3; ++i) {
      r.max_dev_series = std::max(r.max_dev_series, std::abs(g.P[g.node(i, j)] - series) / P0);
      r.max_dev_line = std::max(r.max_dev_line, std::abs(g.P[g.node(i, j)] - line) / P0);
    }
  }
  return r;
}

TEST(PressureDiffusion2D, SealSteadyStateMatchesSeriesResistance) {
  for (double contrast : {0.1, 1e-2, 1e-4}) {
    const SealResult c = run_seal(DiffusionOperator::conservative, contrast);
    const SealResult n = run_seal(DiffusionOperator::node_k, contrast);
    std::printf("  contrast %.0e: conservative dev %.2e (line %.2e); node-K dev %.2e (line %.2e)\n",
                contrast, c.max_dev_series, c.max_dev_line, n.max_dev_series, n.max_dev_line);
    EXPECT_LT(c.max_dev_series, 0.01);
    EXPECT_GT(c.max_dev_line, 0.3);      // the seal takes most of the drop
    EXPECT_LT(n.max_dev_line, 1e-4);     // node-K: the straight line, seal or not
    EXPECT_GT(n.max_dev_series, 0.3);    // ... so the two operators really differ
  }
}

// Steady state of a 2D problem (injection at a point, west/east held, south/north
// no-flow, heterogeneous K): PR's fixed point is the exact discrete steady state (that of
// the implicit reference); the BE splitting's fixed point carries an O(dt) splitting error
// (its steady state solves (Lx + Ly - dt Lx Ly) P = -S), which the test measures.
TEST(PressureDiffusion2D, SteadyStateOfPrIsExactBackwardEulerSplittingIsNot) {
  auto setup = [](PressureGrid& g) {
    for (index_t j = 0; j < g.ny(); ++j)
      for (index_t i = 0; i < g.nx(); ++i)
        g.permeability[g.node(i, j)] = k_for(1.0) * (1 + 0.9 * std::sin(0.7 * i) * std::cos(0.5 * j));
  };
  BoundaryConditions bc;
  bc.west = SideBC::dirichlet(0);
  bc.east = SideBC::dirichlet(1.0);
  Sources src;
  src.injection.push_back({0.3, 0.4, 0.0, 1e-10});
  const index_t N = 40;
  const double dx = 1.0 / N;
  auto solve = [&](AdiScheme scheme, bool implicit, double dt, int steps) {
    PressureGrid g = uniform_grid(N + 1, N + 1, dx, 1.0);
    setup(g);
    PressureSolverOptions opt;
    opt.scheme = scheme;
    PressureSolver solver(fluid(), bc, src, opt);
    for (int s = 0; s < steps; ++s) {
      if (implicit) implicit_pressure_step(solver, g.view(), dt, s * dt, 1.0);
      else solver.step(g.view(), dt, s * dt);
    }
    return g.P;
  };
  // Implicit BE at alpha ~ 1e5 reaches the steady state to ~1e-11 in 10 steps (a larger dt
  // loses digits to cancellation in the rhs dt * S).
  const auto exact = solve(AdiScheme::backward_euler, true, 100.0, 10);
  auto dev = [&](const auto& p) {
    double e = 0;
    for (std::size_t q = 0; q < p.size(); ++q) e = std::max(e, std::abs(p[q] - exact[q]));
    return e;
  };
  // t = 40 s: the slowest mode of this medium decays like exp(-0.6 t).
  const double pr = dev(solve(AdiScheme::peaceman_rachford, false, 50 * dx * dx, 1280));
  const double be_small = dev(solve(AdiScheme::backward_euler, false, 5 * dx * dx, 12800));
  const double be_large = dev(solve(AdiScheme::backward_euler, false, 50 * dx * dx, 1280));
  std::printf("  steady-state deviation: PR %.2e, BE-split alpha 5 %.2e, alpha 50 %.2e\n", pr,
              be_small, be_large);
  EXPECT_LT(pr, 1e-8);
  EXPECT_GT(be_small, 1e-2);        // a large error near the source (P ~ 1.27 there) ...
  EXPECT_GT(be_large, be_small);    // ... that grows with dt: use Rannacher for steady states
}

}  // namespace
