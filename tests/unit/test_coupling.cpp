// Particle <-> grid coupling (SPEC.md section 4): partition of unity of the tent weights,
// the perfect lattice's solid fraction, conservation of the summed seepage force, solid
// velocity, and bit-identical results on every space and thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <random>

#include "hydrofrac/core/grid_coupling.hpp"
#include "hydrofrac/core/lattice_builder.hpp"
#include "hydrofrac/core/pressure_grid.hpp"

namespace {

using namespace hf;
constexpr real pi = std::numbers::pi;

struct ThreadCountGuard {
  explicit ThreadCountGuard(int n) { set_thread_count(n); }
  ~ThreadCountGuard() { set_thread_count(0); }
};

Threads eager() {
  Threads t;
  t.min_parallel = 0;
  return t;
}

TEST(Coupling, TentWeightsSumToOneForEveryParticle) {
  PressureGrid g(21, 17, 0.05, -0.01, 0.02);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<real> ux(-0.2, 1.3), uy(-0.2, 1.0);  // includes outside
  for (int t = 0; t < 20000; ++t) {
    const auto c = cell_position(ux(rng), uy(rng), g.nx(), g.ny(), g.spacing(), g.x0(), g.y0());
    ASSERT_GE(c.ci, 0);
    ASSERT_LE(c.ci, g.nx() - 2);
    ASSERT_GE(c.cj, 0);
    ASSERT_LE(c.cj, g.ny() - 2);
    real sum = 0;
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di) {
        const real w = tent_weight(c.fx, c.fy, di, dj);
        ASSERT_GE(w, 0.0);
        sum += w;
      }
    ASSERT_NEAR(sum, 1.0, 1e-15);
  }
}

TEST(Coupling, DepositConservesParticleCountAndArea) {
  Lattice L = lattice_in_box(60, 1.0, 1.0);
  PressureGrid g = build_grid(1.0, 1.0, L.spec.spacing, 2.0);
  // Jiggle particles, some outside the grid.
  std::mt19937_64 rng(3);
  std::normal_distribution<real> d(0.0, 0.3 * L.spec.spacing);
  for (index_t q = 0; q < L.particles.size(); ++q) {
    L.particles.x[q] += d(rng);
    L.particles.y[q] += d(rng);
    L.particles.fluid_radius[q] *= 0.5;  // solid fractions well below the porosity floor's clamp
  }
  DepositParams<real> prm;
  prm.area_factor = 1.0;
  GridCoupling cpl(L.particles.size(), g, prm);
  cpl.deposit(eager(), L.particles, g, 0.0);
  real count = 0, area = 0;
  for (index_t j = 0; j < g.ny(); ++j)
    for (index_t i = 0; i < g.nx(); ++i) {
      const real A = node_control_area(i, j, g.nx(), g.ny(), g.spacing());
      count += g.number_density[g.node(i, j)] * A;
      area += g.solid_fraction[g.node(i, j)] * A;
    }
  EXPECT_NEAR(count, L.particles.size(), 1e-9 * L.particles.size());
  const real r = L.particles.fluid_radius[0];
  EXPECT_NEAR(area, L.particles.size() * pi * r * r, 1e-12);
}

TEST(Coupling, PerfectLatticeSolidFractionIsPiOverTwoRootThree) {
  Lattice L = lattice_in_box(100, 1.0, 1.0);
  PressureGrid g = build_grid(1.0, 1.0, L.spec.spacing, 2.0);
  ASSERT_EQ(g.nx(), 51);
  const real factor = 2.0 / 3.0;
  DepositParams<real> prm;
  prm.area_factor = factor;
  GridCoupling cpl(L.particles.size(), g, prm);
  cpl.deposit(eager(), L.particles, g, 0.0);
  real sum = 0, lo = 1e9, hi = -1e9;
  int n = 0;
  for (index_t j = 2; j < g.ny() - 2; ++j)
    for (index_t i = 2; i < g.nx() - 2; ++i) {
      const real raw = g.solid_fraction[g.node(i, j)] / factor;
      sum += raw, ++n;
      lo = std::min(lo, raw), hi = std::max(hi, raw);
      EXPECT_NEAR(g.porosity[g.node(i, j)], 1 - g.solid_fraction[g.node(i, j)], 1e-15);
    }
  const real mean = sum / n, exact = pi / (2 * std::sqrt(3.0));
  EXPECT_NEAR(mean, exact, 2e-3 * exact);
  // The rows are incommensurate with the grid: a quenched scatter of about +-3 %.
  EXPECT_GT(lo, 0.88);
  EXPECT_LT(hi, 0.95);
  EXPECT_GT(hi - lo, 0.02);
}

TEST(Coupling, KozenyCarmanAndCutoff) {
  const real d = 1e-6;
  EXPECT_NEAR(kozeny_carman(0.6, d, 0.15), d * d * 0.064 / (180 * 0.36), 1e-30);
  // Below the cutoff the solid fraction is floored: K is capped.
  EXPECT_EQ(kozeny_carman(0.01, d, 0.15), kozeny_carman(0.15, d, 0.15));
  EXPECT_GT(kozeny_carman(0.3, d, 0.15), kozeny_carman(0.6, d, 0.15));
}

// P(x, y) on the grid from a smooth function; returns the exact -integral grad P dA over the
// grid rectangle, by the divergence theorem: (-int [P(R,y) - P(L,y)] dy, ...).
template <class F>
std::pair<real, real> fill_and_integrate(PressureGrid& g, F P) {
  const real X = g.x0() + (g.nx() - 1) * g.spacing(), Y = g.y0() + (g.ny() - 1) * g.spacing();
  for (index_t j = 0; j < g.ny(); ++j)
    for (index_t i = 0; i < g.nx(); ++i)
      g.P[g.node(i, j)] = P(g.x0() + i * g.spacing(), g.y0() + j * g.spacing());
  // Gauss-Legendre-free: fine trapezoid on a 20000-point line, exact to ~1e-9.
  const int m = 20000;
  real ix = 0, iy = 0;
  for (int k = 0; k <= m; ++k) {
    const real w = (k == 0 || k == m) ? 0.5 : 1.0;
    const real y = g.y0() + (Y - g.y0()) * k / m, x = g.x0() + (X - g.x0()) * k / m;
    ix += w * (P(X, y) - P(g.x0(), y)) * (Y - g.y0()) / m;
    iy += w * (P(x, Y) - P(x, g.y0())) * (X - g.x0()) / m;
  }
  return {-ix, -iy};
}

TEST(Coupling, SummedSeepageForceEqualsMinusIntegralOfGradP) {
  Lattice L = lattice_in_box(100, 1.0, 1.0);
  PressureGrid g = build_grid(1.0, 1.0, L.spec.spacing, 2.0);
  GridCoupling cpl(L.particles.size(), g, DepositParams<real>{});
  cpl.deposit(eager(), L.particles, g, 0.0);
  auto total = [&] {
    cpl.seepage(eager(), L.particles, g);
    real fx = 0, fy = 0;
    for (index_t q = 0; q < L.particles.size(); ++q)
      fx += L.particles.fext_x[q], fy += L.particles.fext_y[q];
    return std::pair{fx, fy};
  };
  {  // Linear field: the seepage force is P0 * W on the whole box.
    const auto exact = fill_and_integrate(g, [](real x, real y) { return 3e5 * (1 - y) + 1e5 * x; });
    const auto [fx, fy] = total();
    EXPECT_NEAR(fx, exact.first, 1e-10 * std::abs(exact.first));
    EXPECT_NEAR(fy, exact.second, 1e-10 * std::abs(exact.second));
    EXPECT_NEAR(fy, 3e5 * 1.0, 1e-6);
  }
  {  // A smooth bump off-centre: 1 % (the tolerance).
    const auto exact = fill_and_integrate(g, [](real x, real y) {
      return 1e6 * std::exp(-((x - 0.7) * (x - 0.7) + (y - 0.4) * (y - 0.4)) / 0.05) + 2e5 * y * y;
    });
    const auto [fx, fy] = total();
    EXPECT_NEAR(fx, exact.first, 1e-2 * std::abs(exact.first));
    EXPECT_NEAR(fy, exact.second, 1e-2 * std::abs(exact.second));
  }
}

TEST(Coupling, SeepageForcePointsDownTheGradient) {
  Lattice L = lattice_in_box(40, 1.0, 1.0);
  PressureGrid g = build_grid(1.0, 1.0, L.spec.spacing, 2.0);
  GridCoupling cpl(L.particles.size(), g, DepositParams<real>{});
  cpl.deposit(Serial{}, L.particles, g, 0.0);
  for (index_t j = 0; j < g.ny(); ++j)
    for (index_t i = 0; i < g.nx(); ++i) g.P[g.node(i, j)] = 1e4 * (1.0 - j * g.spacing());
  cpl.seepage(Serial{}, L.particles, g);
  for (index_t q = 0; q < L.particles.size(); ++q) {
    EXPECT_GT(L.particles.fext_y[q], 0.0);  // fluid flows up, drags particles up
    EXPECT_NEAR(L.particles.fext_x[q], 0.0, 1e-9);
  }
}

TEST(Coupling, SolidVelocityOfAUniformTranslation) {
  Lattice L = lattice_in_box(50, 1.0, 1.0);
  PressureGrid g = build_grid(1.0, 1.0, L.spec.spacing, 2.0);
  const real dt = 86400, ux = 2e-5, uy = -3e-5;
  for (index_t q = 0; q < L.particles.size(); ++q) L.particles.x[q] += ux, L.particles.y[q] += uy;
  GridCoupling cpl(L.particles.size(), g, DepositParams<real>{});
  cpl.deposit(eager(), L.particles, g, dt);
  for (index_t o = 0; o < g.size(); ++o) {
    ASSERT_NEAR(g.vsx[o], ux / dt, 1e-9 * ux / dt);  // x + u - x loses ~1e-11
    ASSERT_NEAR(g.vsy[o], uy / dt, 1e-9 * std::abs(uy) / dt);
  }
}

TEST(Coupling, PermeabilityFactorScalesK) {
  Lattice L = lattice_in_box(40, 1.0, 1.0);
  PressureGrid g = build_grid(1.0, 1.0, L.spec.spacing, 2.0);
  GridCoupling cpl(L.particles.size(), g, DepositParams<real>{});
  cpl.deposit(Serial{}, L.particles, g, 0.0);
  const std::vector<real> K0 = g.permeability;
  std::vector<real> f(g.size(), 1.0);
  for (index_t i = 0; i < g.nx(); ++i) f[g.node(i, 5)] = 1e-3;
  cpl.set_permeability_factor(f);
  cpl.deposit(Serial{}, L.particles, g, 0.0);
  for (index_t o = 0; o < g.size(); ++o) EXPECT_DOUBLE_EQ(g.permeability[o], K0[o] * f[o]);
  EXPECT_THROW(cpl.set_permeability_factor(std::vector<real>(3, 1.0)), std::invalid_argument);
}

TEST(Coupling, RefusesBadParameters) {
  PressureGrid g(5, 5, 0.1);
  DepositParams<real> p;
  p.area_factor = 0;
  EXPECT_THROW(GridCoupling(10, g, p), std::invalid_argument);
  p = {};
  p.grain_diameter = -1;
  EXPECT_THROW(GridCoupling(10, g, p), std::invalid_argument);
  p = {};
  p.cutoff = 1.5;
  EXPECT_THROW(GridCoupling(10, g, p), std::invalid_argument);
}

TEST(Coupling, BitIdenticalOnEverySpaceAndThreadCount) {
  auto run = [](auto space, int threads) {
    ThreadCountGuard guard(threads);
    Lattice L = lattice_in_box(200, 1.0, 1.0);
    std::mt19937_64 rng(11);
    std::normal_distribution<real> d(0.0, 0.2 * L.spec.spacing);
    for (index_t q = 0; q < L.particles.size(); ++q) L.particles.x[q] += d(rng);
    PressureGrid g = build_grid(1.0, 1.0, L.spec.spacing, 2.0);
    GridCoupling cpl(L.particles.size(), g, DepositParams<real>{});
    cpl.deposit(space, L.particles, g, 10.0);
    for (index_t o = 0; o < g.size(); ++o) g.P[o] = std::sin(0.37 * o) * 1e5;
    cpl.seepage(space, L.particles, g);
    std::vector<real> out = g.permeability;
    out.insert(out.end(), g.vsx.begin(), g.vsx.end());
    out.insert(out.end(), L.particles.fext_x.begin(), L.particles.fext_x.end());
    out.insert(out.end(), L.particles.fext_y.begin(), L.particles.fext_y.end());
    return out;
  };
  const auto a = run(Serial{}, 1), b = run(eager(), 1), c = run(eager(), 2);
  ASSERT_EQ(a.size(), c.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a[k]), std::bit_cast<std::uint64_t>(b[k])) << k;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(a[k]), std::bit_cast<std::uint64_t>(c[k])) << k;
  }
}

// The binning equals a plain stable sort by cell (ascending particle index within a cell),
// on scrambled particles and on every space and thread count.
TEST(Coupling, BinsAreAStableSortByCellOnEveryThreadCount) {
  Lattice L = lattice_in_box(150, 1.0, 1.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<real> u(-0.1, 1.1);  // far moves, some outside the grid
  for (index_t q = 0; q < L.particles.size(); q += 3) {
    L.particles.x[q] = u(rng);
    L.particles.y[q] = u(rng);
  }
  PressureGrid g = build_grid(1.0, 1.0, L.spec.spacing, 2.0);
  const ParticleView p = L.particles.view();
  const GridView gv = g.view();
  const index_t n = p.n, cells = (gv.nx - 1) * (gv.ny - 1);
  std::vector<index_t> cell(n), want(n);
  for (index_t q = 0; q < n; ++q) {
    const auto c = cell_position(p.x[q], p.y[q], gv.nx, gv.ny, gv.dx, gv.x0, gv.y0);
    cell[q] = c.cj * (gv.nx - 1) + c.ci;
    want[q] = q;
  }
  std::stable_sort(want.begin(), want.end(), [&](index_t a, index_t b) { return cell[a] < cell[b]; });
  auto bin = [&](auto space, int threads) {
    ThreadCountGuard guard(threads);
    std::vector<index_t> scratch(n), first(cells + 1), sorted(n);
    bin_particles(space, p, gv, CellBinsView{scratch.data(), first.data(), sorted.data(), n, cells});
    for (index_t c = 0; c < cells; ++c)
      for (index_t k = first[c]; k < first[c + 1]; ++k) EXPECT_EQ(cell[sorted[k]], c) << k;
    EXPECT_EQ(first[cells], n);
    return sorted;
  };
  EXPECT_EQ(bin(Serial{}, 1), want);
  EXPECT_EQ(bin(eager(), 1), want);
  EXPECT_EQ(bin(eager(), 2), want);
}

}  // namespace
