// The embedding entry points on a caller's own arrays: adi_step on raw grid arrays (steady
// state between two Dirichlet sides is the exact linear profile; same bits as core's
// PressureSolver on the same problem; same bits on Serial/Threads and 1/2 threads),
// relax_cg / relax_sor on raw SoA arrays (same bits as core's Mechanics; 1/2 threads), and
// build_incidence (same CSR as BondStore::build_incidence).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "hydrofrac/core/bond_colouring.hpp"
#include "hydrofrac/core/lattice_builder.hpp"
#include "hydrofrac/core/mechanics.hpp"
#include "hydrofrac/core/pressure_grid.hpp"
#include "hydrofrac/core/pressure_solver.hpp"
#include "hydrofrac/kernels/adi_step.hpp"
#include "hydrofrac/kernels/relax.hpp"

namespace {

using namespace hf;

struct ThreadCountGuard {
  explicit ThreadCountGuard(int n) { set_thread_count(n); }
  ~ThreadCountGuard() { set_thread_count(0); }
};

template <class A, class B>  // any two vectors of doubles (plain or staggered_vector)
bool same_bits(const A& a, const B& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// A user's grid: plain vectors, heterogeneous porosity and permeability.
struct UserGrid {
  index_t nx, ny;
  double dx;
  std::vector<double> P, phi, K, vx, vy;
  UserGrid(index_t nx_, index_t ny_, double dx_, unsigned seed) : nx(nx_), ny(ny_), dx(dx_) {
    const auto m = static_cast<std::size_t>(nx) * ny;
    P.assign(m, 0); phi.assign(m, 0); K.assign(m, 0); vx.assign(m, 0); vy.assign(m, 0);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    for (std::size_t n = 0; n < m; ++n) {
      phi[n] = 0.1 + 0.2 * u(rng);
      K[n] = 1e-14 * (0.5 + u(rng));
      P[n] = 1e5 * u(rng);
      vx[n] = 1e-9 * (u(rng) - 0.5);
      vy[n] = 1e-9 * (u(rng) - 0.5);
    }
  }
  GridView view(bool velocity) {
    GridView g;
    g.P = P.data(); g.porosity = phi.data(); g.permeability = K.data();
    if (velocity) { g.vsx = vx.data(); g.vsy = vy.data(); }
    g.nx = nx; g.ny = ny; g.dx = dx;
    return g;
  }
};

template <class Space>
void user_adi_steps(Space space, UserGrid& u, AdiMethod method, int steps, double dt,
                    bool velocity, double west, double east) {
  std::vector<std::uint8_t> fixed(u.P.size());
  adi_mark_sides(u.nx, u.ny, adi_west | adi_east, fixed.data());
  AdiBoundary bc;
  bc.fixed = fixed.data();
  bc.half.v[1] = bc.end.v[1] = west;
  bc.half.v[2] = bc.end.v[2] = east;
  AdiStepParams prm;
  prm.method = method;
  std::vector<double> scratch(adi_step_scratch_size(u.nx, u.ny, prm.slots));
  const GridView g = u.view(velocity);
  ASSERT_EQ(adi_step_check(g, bc, prm, dt), nullptr);
  adi_set_held(bc, bc.end, u.nx, u.ny, u.P.data());
  for (int s = 0; s < steps; ++s)
    adi_step(space, g, bc, prm, dt, adi_step_scratch(scratch.data(), u.nx, u.ny));
}

TEST(EmbedAdiStep, SteadyStateBetweenDirichletSidesIsLinearInX) {
  // Uniform phi, K: the steady state of eq. 9 with (1 + beta P) ~ 1 is P linear in x; the
  // (1 + beta P) factor bends it by O(beta dP) ~ 5e-5 relative, so use a small dP.
  for (AdiMethod method : {AdiMethod::backward_euler, AdiMethod::peaceman_rachford}) {
    UserGrid u(33, 17, 0.01, 3);
    std::fill(u.phi.begin(), u.phi.end(), 0.2);
    std::fill(u.K.begin(), u.K.end(), 1e-14);
    const double west = 1000, east = 0;
    // Diffusivity K / (mu phi beta) ~ 0.11 m^2/s; L = 0.32 m: tau ~ 1 s. BE takes big steps;
    // PR (not L-stable) needs steps near the grid time scale to damp the fast modes.
    const double dt = method == AdiMethod::backward_euler ? 5.0 : 2e-4;
    const int steps = method == AdiMethod::backward_euler ? 40 : 40000;
    user_adi_steps(Serial{}, u, method, steps, dt, false, west, east);
    double err = 0;
    for (index_t j = 0; j < u.ny; ++j)
      for (index_t i = 0; i < u.nx; ++i) {
        const double exact = west + (east - west) * i / (u.nx - 1.0);
        err = std::max(err, std::fabs(u.P[j * u.nx + i] - exact));
      }
    EXPECT_LT(err, 1e-6 * west) << "method " << int(method);
  }
}

TEST(EmbedAdiStep, SameBitsAsPressureSolver) {
  for (AdiMethod method : {AdiMethod::peaceman_rachford, AdiMethod::backward_euler}) {
    UserGrid u(29, 23, 0.02, 7);
    PressureGrid g(29, 23, 0.02);
    for (auto [to, from] : {std::pair{&g.P, &u.P}, {&g.porosity, &u.phi},
                            {&g.permeability, &u.K}, {&g.vsx, &u.vx}, {&g.vsy, &u.vy}})
      to->assign(from->begin(), from->end());
    BoundaryConditions bc;
    bc.west = SideBC::dirichlet(2e5);
    bc.east = SideBC::dirichlet(-3e4);
    PressureSolverOptions o;
    o.scheme = method == AdiMethod::backward_euler ? AdiScheme::backward_euler
                                                   : AdiScheme::peaceman_rachford;
    PressureSolver solver(FluidParams{}, bc, {}, o);
    for (int s = 0; s < 5; ++s) solver.step(g.view(), 0.05, 0.05 * s);
    user_adi_steps(Threads{}, u, method, 5, 0.05, true, 2e5, -3e4);
    EXPECT_TRUE(same_bits(u.P, g.P)) << "method " << int(method);
  }
}

TEST(EmbedAdiStep, SameBitsOnSerialThreadsAndThreadCounts) {
  UserGrid a(70, 90, 0.01, 11), b = a, c = a;
  user_adi_steps(Serial{}, a, AdiMethod::peaceman_rachford, 3, 0.01, true, 1e5, 0);
  {
    ThreadCountGuard one(1);
    user_adi_steps(Threads{0}, b, AdiMethod::peaceman_rachford, 3, 0.01, true, 1e5, 0);
  }
  {
    ThreadCountGuard two(2);
    user_adi_steps(Threads{0}, c, AdiMethod::peaceman_rachford, 3, 0.01, true, 1e5, 0);
  }
  EXPECT_TRUE(same_bits(a.P, b.P));
  EXPECT_TRUE(same_bits(a.P, c.P));
}

TEST(EmbedAdiStep, CheckNamesBadArguments) {
  UserGrid u(4, 4, 0.1, 1);
  std::vector<std::uint8_t> fixed(16, 0);
  AdiBoundary bc;
  AdiStepParams prm;
  EXPECT_NE(adi_step_check(u.view(false), bc, prm, 1.0), nullptr);  // no fixed codes
  bc.fixed = fixed.data();
  EXPECT_EQ(adi_step_check(u.view(false), bc, prm, 1.0), nullptr);
  EXPECT_NE(adi_step_check(u.view(false), bc, prm, 0.0), nullptr);
  GridView g = u.view(false);
  g.nx = 1;
  EXPECT_NE(adi_step_check(g, bc, prm, 1.0), nullptr);
}

// A user's lattice as plain arrays (copied from the builder), compressed by two walls.
struct UserLattice {
  std::vector<double> x, y, r, fx, fy, fext_x, fext_y, rest, k;
  std::vector<float> strength;
  std::vector<std::uint8_t> flags, broken;
  std::vector<index_t> bi, bj, first, bond;
  std::vector<double> scratch;
  explicit UserLattice(const Lattice& L) {
    const auto& p = L.particles;
    const auto& b = L.bonds;
    x = p.x; y = p.y; r = p.radius; fx = p.fx; fy = p.fy; fext_x = p.fext_x; fext_y = p.fext_y;
    flags = p.flags; rest = b.rest; k = b.k; strength = b.strength; broken = b.broken;
    bi = b.i; bj = b.j;
    const auto n = static_cast<index_t>(x.size()), nb = static_cast<index_t>(bi.size());
    first.resize(n + 1); bond.resize(2 * nb);
    EXPECT_TRUE(build_incidence(n, bi.data(), bj.data(), nb, first.data(), bond.data()));
    scratch.assign(relax_scratch_size(n, nb), 0);
  }
  index_t n() const { return static_cast<index_t>(x.size()); }
  index_t nb() const { return static_cast<index_t>(bi.size()); }
  ParticleView pv() {
    ParticleView p;
    p.x = x.data(); p.y = y.data(); p.radius = r.data(); p.fx = fx.data(); p.fy = fy.data();
    p.fext_x = fext_x.data(); p.fext_y = fext_y.data(); p.flags = flags.data(); p.n = n();
    return p;
  }
  BondView bv() { return {bi.data(), bj.data(), rest.data(), k.data(), strength.data(), broken.data(), nb()}; }
  IncidenceView iv() { return {first.data(), bond.data(), n()}; }
  RelaxScratch sv() { return relax_scratch(scratch.data(), n(), nb()); }
};

Lattice test_lattice() {
  Lattice L = lattice_in_box(14, 1.0, 1.0, 1e3, 1.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  for (index_t q = 0; q < L.particles.size(); ++q) {  // a perturbed start
    L.particles.x[q] += u(rng) * L.spec.spacing;
    L.particles.y[q] += u(rng) * L.spec.spacing;
    L.particles.fext_y[q] = 0.5 * u(rng);
  }
  for (index_t e = 0; e < L.bonds.size(); e += 7) L.bonds.broken[e] = 1;
  L.bonds.build_incidence(L.particles.size());
  return L;
}

TEST(EmbedRelax, BuildIncidenceMatchesBondStore) {
  const Lattice L = test_lattice();
  UserLattice u(L);
  const IncidenceView a = u.iv(), b = L.bonds.incidence();
  ASSERT_EQ(a.n, b.n);
  for (index_t q = 0; q <= a.n; ++q) ASSERT_EQ(a.first[q], b.first[q]);
  for (index_t c = 0; c < a.first[a.n]; ++c) ASSERT_EQ(a.bond[c], b.bond[c]);
  index_t bad_j[1] = {99}, ok_i[1] = {0}, f[3], bo[2];
  EXPECT_FALSE(build_incidence(2, ok_i, bad_j, 1, f, bo));
}

// The same relaxation through Mechanics and through the kernel driver on copied arrays.
void compare_with_mechanics(RelaxScheme scheme) {
  Lattice L = test_lattice();
  UserLattice u(L);
  MechanicsParams mp;
  mp.scheme = scheme;
  mp.tolerance = 1e-9;
  mp.gravity = 9.81;
  mp.solid_density = 2700;
  mp.fluid_density = 1000;
  Mechanics m(L.particles, L.bonds, mp);
  m.place_wall_at_extent(WallSide::bottom);
  m.place_wall_at_extent(WallSide::top);
  WallSpec top = m.wall(WallSide::top);
  top.position -= 0.01;
  m.set_wall(WallSide::top, top);
  const Walls w = m.walls();
  const BodyForce g = m.body_force();
  const RelaxReport rm = m.relax();
  ASSERT_TRUE(rm.converged);

  RelaxParams prm;
  prm.tolerance = mp.tolerance;
  prm.max_iterations = mp.max_iterations;
  prm.force_scale = m.force_scale();
  prm.box_width = (*std::max_element(u.x.begin(), u.x.end()) -
                   *std::min_element(u.x.begin(), u.x.end())) + 2 * u.r[0];
  double rest_sum = 0;  // Mechanics' mean rest length, summed in the same order
  for (double v : u.rest) rest_sum += v;
  prm.line_cap = 0.5 * (rest_sum / u.nb());
  prm.kmin = 1e-12 * 1e3;
  RelaxResult ru;
  if (scheme == RelaxScheme::cg) {
    ru = relax_cg(Threads{mp.min_parallel}, u.pv(), u.bv(), u.iv(), w, g, prm, u.sv());
  } else {
    const Colouring col = colour_bond_graph(L.bonds, L.particles.size());
    ru = relax_sor(Threads{mp.min_parallel}, u.pv(), u.bv(), u.iv(), w, g,
                   ColouringView{col.members.data(), col.first.data(), col.colours}, prm, u.sv());
  }
  EXPECT_TRUE(ru.converged);
  EXPECT_EQ(ru.iterations, rm.iterations);
  EXPECT_EQ(ru.force_evaluations, rm.force_evaluations);
  EXPECT_TRUE(same_bits(u.x, L.particles.x));
  EXPECT_TRUE(same_bits(u.y, L.particles.y));
  EXPECT_TRUE(same_bits(u.fy, L.particles.fy));
  // Equilibrium, independently of the driver: net force on every particle below tolerance.
  double fmax = 0;
  for (index_t q = 0; q < u.n(); ++q) fmax = std::max(fmax, std::hypot(u.fx[q], u.fy[q]));
  EXPECT_LE(fmax / prm.force_scale, prm.tolerance);
}

TEST(EmbedRelax, CgSameBitsAsMechanics) { compare_with_mechanics(RelaxScheme::cg); }
TEST(EmbedRelax, SorSameBitsAsMechanics) { compare_with_mechanics(RelaxScheme::sor); }

TEST(EmbedRelax, CgSameBitsOnOneAndTwoThreads) {
  const Lattice L = test_lattice();
  UserLattice a(L), b(L);
  const double ymin = *std::min_element(a.y.begin(), a.y.end());
  for (UserLattice* l : {&a, &b})  // the bottom row held
    for (index_t q = 0; q < l->n(); ++q)
      if (l->y[q] < ymin + 0.2 * L.spec.spacing) l->flags[q] |= particle_fixed;
  const Walls w{};
  RelaxParams prm;
  prm.force_scale = 1e3 * L.spec.spacing;
  prm.line_cap = 0.5 * L.spec.spacing;
  prm.kmin = 1e-9;
  prm.tolerance = 1e-9;
  const BodyForce g{0, -0.3};
  RelaxResult ra, rb;
  {
    ThreadCountGuard one(1);
    ra = relax_cg(Threads{0}, a.pv(), a.bv(), a.iv(), w, g, prm, a.sv());
  }
  {
    ThreadCountGuard two(2);
    rb = relax_cg(Threads{0}, b.pv(), b.bv(), b.iv(), w, g, prm, b.sv());
  }
  EXPECT_TRUE(ra.converged);
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_TRUE(same_bits(a.x, b.x));
  EXPECT_TRUE(same_bits(a.y, b.y));
}

}  // namespace
