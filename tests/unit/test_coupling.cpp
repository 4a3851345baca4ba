// Particle <-> grid coupling (SPEC.md section 4): partition of unity of the tent weights,
// the perfect lattice's solid fraction, conservation of the summed seepage force, solid
// velocity, and bit-identical results on every space and thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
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
  const std::vector<real> K0(g.permeability.begin(), g.permeability.end());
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
  auto run = [](auto space, int threads, index_t nx) {
    ThreadCountGuard guard(threads);
    Lattice L = lattice_in_box(nx, 1.0, 1.0);
    std::mt19937_64 rng(11);
    std::normal_distribution<real> d(0.0, 0.2 * L.spec.spacing);
    for (index_t q = 0; q < L.particles.size(); ++q) L.particles.x[q] += d(rng);
    PressureGrid g = build_grid(1.0, 1.0, L.spec.spacing, 2.0);
    GridCoupling cpl(L.particles.size(), g, DepositParams<real>{});
    cpl.deposit(space, L.particles, g, 10.0);
    for (index_t o = 0; o < g.size(); ++o) g.P[o] = std::sin(0.37 * o) * 1e5;
    cpl.seepage(space, L.particles, g);
    std::vector<real> out(g.permeability.begin(), g.permeability.end());
    out.insert(out.end(), g.vsx.begin(), g.vsx.end());
    out.insert(out.end(), L.particles.fext_x.begin(), L.particles.fext_x.end());
    out.insert(out.end(), L.particles.fext_y.begin(), L.particles.fext_y.end());
    return out;
  };
  // nx = 100: the paper's 11 500 particles on 51^2 nodes; d: the default serial thresholds on
  // two threads (each pass parallel or not by its size)
  for (const index_t nx : {100, 200}) {
    SCOPED_TRACE(testing::Message() << "nx " << nx);
    const auto a = run(Serial{}, 1, nx), b = run(eager(), 1, nx), c = run(eager(), 2, nx),
               d = run(Threads{}, 2, nx);
    ASSERT_EQ(a.size(), c.size());
    ASSERT_EQ(a.size(), d.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a[k]), std::bit_cast<std::uint64_t>(b[k])) << k;
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a[k]), std::bit_cast<std::uint64_t>(c[k])) << k;
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a[k]), std::bit_cast<std::uint64_t>(d[k])) << k;
    }
  }
}

// The binning equals a plain stable sort by cell row (ascending particle index within a
// row), on scrambled particles and on every space, thread count and chunk count.
TEST(Coupling, BinsAreAStableSortByCellRowOnEveryThreadCount) {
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
  const index_t n = p.n, rows = gv.ny - 1;
  std::vector<index_t> row(n), want(n);
  for (index_t q = 0; q < n; ++q) {
    row[q] = cell_position(p.x[q], p.y[q], gv.nx, gv.ny, gv.dx, gv.x0, gv.y0).cj;
    want[q] = q;
  }
  std::stable_sort(want.begin(), want.end(), [&](index_t a, index_t b) { return row[a] < row[b]; });
  auto bin = [&](auto space, int threads, index_t chunks) {
    ThreadCountGuard guard(threads);
    std::vector<index_t> by_row(n), row_counts(bin_row_counts_size(gv.ny, chunks));
    const CellBinsView bins{by_row.data(), row_counts.data(), n, rows, chunks};
    bin_particles(space, p, gv, bins);
    for (index_t cj = 0; cj < rows; ++cj)
      for (index_t k = cell_row_begin(bins, cj); k < cell_row_end(bins, cj); ++k)
        EXPECT_EQ(row[by_row[k]], cj) << k;
    EXPECT_EQ(cell_row_end(bins, rows - 1), n);
    return by_row;
  };
  for (index_t chunks : {1, 2, 3, 8}) {
    EXPECT_EQ(bin(Serial{}, 1, chunks), want) << chunks;
    EXPECT_EQ(bin(eager(), 1, chunks), want) << chunks;
    EXPECT_EQ(bin(eager(), 2, chunks), want) << chunks;
  }
}

// The row-packed deposit sums exactly what a plain per-node gather sums, in the same order,
// for every field, on a disordered lattice that overhangs the grid (clamped
// particles), with solid velocity and a permeability factor, for several slot counts; on a
// grid of spacing `ratio` lattice spacings.
void check_deposit_against_plain_gather(real ratio) {
  SCOPED_TRACE(ratio);
  Lattice L = lattice_in_box(120, 1.0, 1.0);
  std::mt19937_64 rng(5);
  std::normal_distribution<real> d(0.0, 0.3 * L.spec.spacing);
  for (index_t q = 0; q < L.particles.size(); ++q) {
    L.particles.x_prev[q] = L.particles.x[q];
    L.particles.y_prev[q] = L.particles.y[q];
    L.particles.x[q] += d(rng);
    L.particles.y[q] += d(rng);
    L.particles.fluid_radius[q] *= 1.0 + 0.1 * std::sin(0.3 * q);
  }
  PressureGrid g = build_grid(1.0, 1.0, L.spec.spacing, ratio);
  const ParticleView p = L.particles.view();
  const index_t n = p.n, nx = g.nx(), ny = g.ny(), cells = (nx - 1) * (ny - 1);
  std::vector<index_t> by_row(n), row_counts(ny - 1);
  const CellBinsView bins{by_row.data(), row_counts.data(), n, ny - 1, 1};
  bin_particles(Serial{}, p, g.view(), bins);
  // The reference's own bins: a plain stable sort by cell.
  const GridView gv = g.view();
  std::vector<index_t> cell(n), sorted(n), first(cells + 1, 0);
  for (index_t q = 0; q < n; ++q) {
    const auto c = cell_position(p.x[q], p.y[q], nx, ny, gv.dx, gv.x0, gv.y0);
    cell[q] = c.cj * (nx - 1) + c.ci;
    sorted[q] = q;
    ++first[cell[q] + 1];
  }
  std::stable_sort(sorted.begin(), sorted.end(), [&](index_t a, index_t b) { return cell[a] < cell[b]; });
  for (index_t c = 0; c < cells; ++c) first[c + 1] += first[c];
  std::vector<real> factor(g.size());
  for (index_t o = 0; o < g.size(); ++o) factor[o] = 1.0 + 0.5 * std::cos(0.1 * o);
  DepositParams<real> prm;
  prm.dt = 0.5;
  prm.permeability_factor = factor.data();

  // Reference: for every node, its up-to-four cells (cj, then ci, ascending), every particle
  // by index, tent coordinates recomputed per visit.
  std::vector<real> want_sf(g.size()), want_n(g.size()), want_vx(g.size()), want_vy(g.size());
  std::vector<real> scale_vx(g.size()), scale_vy(g.size());  // the same sums of |terms|
  for (index_t j = 0; j < ny; ++j)
    for (index_t i = 0; i < nx; ++i) {
      real area = 0, count = 0, mx = 0, my = 0, ax = 0, ay = 0;
      for (index_t cj = std::max<index_t>(j - 1, 0); cj <= std::min<index_t>(j, ny - 2); ++cj)
        for (index_t ci = std::max<index_t>(i - 1, 0); ci <= std::min<index_t>(i, nx - 2); ++ci) {
          const index_t c = cj * (nx - 1) + ci;
          for (index_t k = first[c]; k < first[c + 1]; ++k) {
            const index_t q = sorted[k];
            const auto cp = cell_position(p.x[q], p.y[q], nx, ny, gv.dx, gv.x0, gv.y0);
            const real w = tent_weight(cp.fx, cp.fy, i - ci, j - cj);
            const real rf = p.fluid_radius[q];
            area += w * real(3.14159265358979323846) * rf * rf;
            count += w;
            mx += w * (p.x[q] - p.x_prev[q]);
            my += w * (p.y[q] - p.y_prev[q]);
            ax += std::abs(w * (p.x[q] - p.x_prev[q]));
            ay += std::abs(w * (p.y[q] - p.y_prev[q]));
          }
        }
      const index_t o = j * nx + i;
      const real inv_area = 1 / node_control_area(i, j, nx, ny, gv.dx);
      const real rho = std::min(prm.area_factor * area * inv_area, 1 - prm.min_porosity);
      want_sf[o] = rho;
      want_n[o] = count * inv_area;
      want_vx[o] = count > 0 ? mx * (1 / prm.dt) / count : 0;
      want_vy[o] = count > 0 ? my * (1 / prm.dt) / count : 0;
      scale_vx[o] = count > 0 ? ax / prm.dt / count : 0;
      scale_vy[o] = count > 0 ? ay / prm.dt / count : 0;
    }
  // Same sums in the same order; GCC may contract a * b + c into an fma differently in the
  // two loops (-ffp-contract=fast), so allow 4 ulps (a change of order or a lost term moves
  // the sums by far more: one particle is ~1e-2 of a node's sum).
  // The velocity sums cancel, so their rounding is measured against the sum of |terms|.
  auto near = [](real a, real b, real scale) {
    return std::abs(a - b) <= 4 * std::numeric_limits<real>::epsilon() * scale;
  };
  auto close = [&](real a, real b) { return near(a, b, std::abs(b)); };
  // And the bands' split changes no bit: every slot and thread count equals one slot.
  std::vector<real> first_vsx;
  for (int threads : {1, 2})
    for (index_t slots : {1, 2, 3, 7}) {
      ThreadCountGuard guard(threads);
      std::fill(g.solid_fraction.begin(), g.solid_fraction.end(), -1.0);
      std::vector<real> values(deposit_values_size(bins, slots));
      std::vector<index_t> offsets(deposit_offsets_size(nx, slots));
      deposit_particles(eager(), p, g.view(), bins, prm,
                        DepositScratch<real>{values.data(), offsets.data()}, slots);
      if (first_vsx.empty()) first_vsx.assign(g.vsx.begin(), g.vsx.end());
      for (index_t o = 0; o < g.size(); ++o)
        ASSERT_EQ(std::bit_cast<std::uint64_t>(g.vsx[o]), std::bit_cast<std::uint64_t>(first_vsx[o]))
            << o << " slots " << slots << " threads " << threads;
      for (index_t o = 0; o < g.size(); ++o) {
        ASSERT_PRED2(close, g.solid_fraction[o], want_sf[o]) << o << " slots " << slots;
        ASSERT_EQ(g.porosity[o], 1 - g.solid_fraction[o]) << o;
        // K amplifies rho's last-ulp difference ((1 - rho)^3 / rho^2): check it from rho.
        ASSERT_PRED2(close, g.permeability[o],
                     kozeny_carman(g.solid_fraction[o], prm.grain_diameter, prm.cutoff) * factor[o]);
        ASSERT_PRED2(close, g.number_density[o], want_n[o]) << o;
        ASSERT_PRED3(near, g.vsx[o], want_vx[o], scale_vx[o]) << o;
        ASSERT_PRED3(near, g.vsy[o], want_vy[o], scale_vy[o]) << o;
      }
    }
}

// The paper's grid (ratio 2), the finest one (ratio 1: some cells empty) and a 5 x 5 one
// (hundreds of particles per cell).
TEST(Coupling, DepositEqualsAPlainNodeGather) {
  for (real ratio : {2.0, 1.0, 30.0}) check_deposit_against_plain_gather(ratio);
}

}  // namespace
