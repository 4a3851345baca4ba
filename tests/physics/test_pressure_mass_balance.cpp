// Mass balance of the ADI solver of eq. (9): with no-flow sides and a volume-rate source,
// the stored fluid sum_n V_n phi_n beta P_n (V_n the node's control area; the quantity the
// conservative discretisation conserves while phi is constant) equals the injected volume
// Q t within 1e-10 relative after every step, on a heterogeneous medium, for every scheme,
// from alpha ~ 1e-2 to 1e6. Also the pressure-held point source follows P = rate * t.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hydrofrac/core/pressure_reference.hpp"
#include "pressure_fixture.hpp"

namespace {

using namespace hf;
using namespace hftest;

PressureGrid heterogeneous_grid(index_t nx, index_t ny, double dx, unsigned seed) {
  PressureGrid g(nx, ny, dx);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (index_t n = 0; n < g.size(); ++n) {
    g.porosity[n] = 0.1 + 0.25 * u(rng);
    g.permeability[n] = k_for(1.0) * std::pow(10.0, -3.0 * u(rng));  // 3 decades
  }
  return g;
}

void check_balance(AdiScheme scheme, double dt, int steps, DiffusionOperator op) {
  SCOPED_TRACE(::testing::Message() << "scheme " << static_cast<int>(scheme) << " dt " << dt);
  const double dx = 0.02;
  PressureGrid g = heterogeneous_grid(41, 31, dx, 7);
  Sources src;
  src.injection.push_back({0.3, 0.25, 0.05, 2e-9});   // a disc
  src.injection.push_back({0.0, 0.6, 0.0, 1e-9});     // a corner node
  src.injection.push_back({0.55, 0.1, 0.0, -5e-10});  // an extraction node
  PressureSolverOptions opt;
  opt.scheme = scheme;
  opt.op = op;
  PressureSolver solver(fluid(), BoundaryConditions{}, src, opt);
  const double q = solver.injection_rate();
  ASSERT_NEAR(q, 2.5e-9, 1e-22);
  double worst = 0;
  for (int s = 0; s < steps; ++s) {
    solver.step(g.view(), dt, s * dt);
    const double injected = q * (s + 1) * dt;
    const double stored = solver.stored_fluid(g.view());
    worst = std::max(worst, std::abs(stored - injected) / injected);
    ASSERT_LT(std::abs(stored - injected), 1e-10 * injected) << "step " << s;
  }
  std::printf("  scheme %d dt %.0e: worst relative imbalance %.2e\n", static_cast<int>(scheme), dt,
              worst);
}

TEST(PressureMassBalance, StoredFluidEqualsInjectedVolume) {
  // D_max = 1 m^2/s, dx = 0.02: alpha = D dt / dx^2 = 2500 dt.
  for (AdiScheme s : {AdiScheme::peaceman_rachford, AdiScheme::backward_euler, AdiScheme::rannacher})
    for (double dt : {4e-6, 4e-3, 4e2})
      check_balance(s, dt, 30, DiffusionOperator::conservative);
}

TEST(PressureMassBalance, ImplicitReferenceConservesToo) {
  const double dx = 0.02, dt = 1e-3;
  PressureGrid g = heterogeneous_grid(21, 17, dx, 3);
  Sources src;
  src.injection.push_back({0.2, 0.16, 0.03, 1e-9});
  PressureSolver solver(fluid(), BoundaryConditions{}, src, {});
  for (int s = 0; s < 10; ++s) {
    implicit_pressure_step(solver, g.view(), dt, s * dt, s % 2 ? 0.5 : 1.0);
    const double injected = 1e-9 * (s + 1) * dt;
    EXPECT_NEAR(solver.stored_fluid(g.view()), injected, 1e-10 * injected);
  }
}

TEST(PressureMassBalance, NodeKOperatorIsNotConservative) {
  // The legacy operator loses or creates fluid where K varies: documents why it is not
  // the default.
  const double dx = 0.02, dt = 4e-3;
  PressureGrid g = heterogeneous_grid(41, 31, dx, 7);
  Sources src;
  src.injection.push_back({0.3, 0.25, 0.05, 2e-9});
  PressureSolverOptions opt;
  opt.op = DiffusionOperator::node_k;
  PressureSolver solver(fluid(), BoundaryConditions{}, src, opt);
  for (int s = 0; s < 30; ++s) solver.step(g.view(), dt, s * dt);
  const double injected = 2e-9 * 30 * dt;
  EXPECT_GT(std::abs(solver.stored_fluid(g.view()) - injected), 1e-3 * injected);
}

TEST(PressureSources, HeldSourceFollowsRateAndCap) {
  const double dx = 0.02, dt = 0.01;
  PressureGrid g = uniform_grid(41, 41, dx, 1e-3);
  Sources src;
  PressureSource ps;
  ps.x = 0.4; ps.y = 0.4; ps.rate = 100.0; ps.cap = 35.0;
  src.held.push_back(ps);
  PressureSource disc = ps;
  disc.x = 0.1; disc.y = 0.7; disc.radius = 0.045; disc.rate = 10.0;
  disc.cap = std::numeric_limits<double>::infinity();
  src.held.push_back(disc);
  BoundaryConditions bc{SideBC::dirichlet(0), SideBC::dirichlet(0), SideBC::dirichlet(0),
                        SideBC::dirichlet(0, 50.0)};  // north ramps at 50 Pa/s
  PressureSolver solver(fluid(), bc, src, {});
  for (int s = 0; s < 50; ++s) {
    solver.step(g.view(), dt, s * dt);
    const double t = (s + 1) * dt;
    EXPECT_NEAR(g.P[g.node(20, 20)], std::min(100.0 * t, 35.0), 1e-12);
    // Nodes within 0.045 of (0.1, 0.7): 21 nodes (|di|,|dj| <= 2 with di^2+dj^2 <= 5).
    int held = 0;
    for (index_t j = 0; j < 41; ++j)
      for (index_t i = 0; i < 41; ++i)
        if (std::abs(g.P[g.node(i, j)] - 10.0 * t) < 1e-12) ++held;
    EXPECT_EQ(held, 21);
    EXPECT_NEAR(g.P[g.node(7, 40)], 50.0 * t, 1e-12);
    EXPECT_EQ(g.P[g.node(0, 7)], 0.0);
    // Pressure diffuses away from the source and stays between 0 and the source value.
    EXPECT_GT(g.P[g.node(21, 20)], 0.0);
    EXPECT_LT(g.P[g.node(21, 20)], g.P[g.node(20, 20)]);
  }
}

TEST(PressureSources, UniformDilationFollowsTheSourceTerm) {
  // u_s = (d x, 0): div u_s = d, u_s . grad P = 0 on a uniform field, so eq. 9 gives
  // phi beta dP/dt = -(1 + beta P) d, i.e. 1 + beta P = exp(-d t / phi). The source is
  // explicit (lagged), so the error is first order in dt. D = 1e-3 m^2/s (alpha = D dt / dx^2
  // = 8e5 at 10 steps): the field stays uniform for any D, but with D = 1 (alpha 8e8) the
  // solve's rounding, amplified by alpha, was 1-3 % of e20: with FMA contraction turned off
  // it put the observed order below 0.9 (0.887; 0.922 with D = 1e-3 or 1e-6).
  const double dx = 0.05, d = 1e-12, t_end = 2e7;  // d t / phi = 1e-4: P ~ -2.2e5 Pa
  auto run = [&](int steps) {
    PressureGrid g = uniform_grid(11, 9, dx, 1e-3);
    for (index_t j = 0; j < 9; ++j)
      for (index_t i = 0; i < 11; ++i) g.vsx[g.node(i, j)] = d * i * dx;
    PressureSolver solver(fluid(), BoundaryConditions{}, {}, {});
    for (int s = 0; s < steps; ++s) solver.step(g.view(), t_end / steps, s * t_end / steps);
    const double exact = (std::exp(-d * t_end / phi) - 1) / beta;
    double e = 0;
    for (double p : g.P) e = std::max(e, std::abs(p - exact) / std::abs(exact));
    return e;
  };
  const double e10 = run(10), e20 = run(20);
  EXPECT_LT(e10, 1e-4);
  EXPECT_NEAR(observed_order(e10, e20), 1.0, 0.1);
}

TEST(PressureSources, AdvectionOfALinearProfileIsExact) {
  // u_s = (U, 0) uniform, P = P0 + G (x - U t) solves eq. 9 (zero Laplacian, div u_s = 0)
  // with west/east values ramped in time; upwind differences are exact on it. (The
  // nonlinear flux term beta (K/mu) G^2 adds ~1e-5 Pa; the advected shift is 200 Pa.)
  const double dx = 0.05, U = 1e-3, G = 1e3, P0 = 100.0, L = 1.0;
  PressureGrid g = uniform_grid(21, 5, dx, 1e-2);
  for (index_t n = 0; n < g.size(); ++n) g.vsx[n] = U;
  for (index_t j = 0; j < 5; ++j)
    for (index_t i = 0; i < 21; ++i) g.P[g.node(i, j)] = P0 + G * i * dx;
  BoundaryConditions bc;
  bc.west = SideBC::dirichlet(P0, -G * U);
  bc.east = SideBC::dirichlet(P0 + G * L, -G * U);
  PressureSolver solver(fluid(), bc, {}, {});
  const double dt = 5.0;
  for (int s = 0; s < 40; ++s) solver.step(g.view(), dt, s * dt);
  const double t = 40 * dt;
  for (index_t j = 0; j < 5; ++j)
    for (index_t i = 0; i < 21; ++i)
      EXPECT_NEAR(g.P[g.node(i, j)], P0 + G * (i * dx - U * t), 1e-4) << i << "," << j;
}

}  // namespace
