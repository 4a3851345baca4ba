// Unit tests of the lattice kernels and the Mechanics host API: forces against a serial
// per-bond reference on random inputs, on Serial and Threads (1 and 2 threads, same bits),
// the two-pass and fused forms, walls, repulsion, virial stress of an affine strain,
// principal stresses, colouring, strength disorder, parameter validation, state round trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <random>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "hydrofrac/core/bond_colouring.hpp"
#include "hydrofrac/core/lattice_builder.hpp"
#include "hydrofrac/core/mechanics.hpp"
#include "hydrofrac/core/strength_disorder.hpp"
#include "hydrofrac/exec/exec.hpp"
#include "hydrofrac/kernels/lattice_forces.hpp"
#include "hydrofrac/kernels/lattice_stress.hpp"
#include "hydrofrac/kernels/relax_kernels.hpp"

namespace {

using namespace hf;
constexpr real kSqrt3 = 1.7320508075688772;

// A perturbed 70 x 80 lattice (5600 particles, above the parallel threshold) with some
// broken bonds, random external forces and random stiffnesses.
Lattice random_lattice(std::uint64_t seed) {
  LatticeSpec s;
  s.nx = 70;
  s.ny = 80;
  Lattice L = build_lattice(s);
  std::mt19937_64 g(seed);
  auto u = [&] { return static_cast<real>(g() >> 11) * 0x1.0p-53 - 0.5; };
  auto& p = L.particles;
  for (index_t q = 0; q < p.size(); ++q) {
    p.x[q] += 0.05 * u();
    p.y[q] += 0.05 * u();
    p.fext_x[q] = 1e-3 * u();
    p.fext_y[q] = 1e-3 * u();
  }
  for (index_t e = 0; e < L.bonds.size(); ++e) {
    L.bonds.k[e] = 1 + 0.5 * u();
    if (g() % 7 == 0) L.bonds.broken[e] = 1;
  }
  return L;
}

Walls test_walls() {
  Walls w;
  w.left = 0.2;  // cuts into the first column (x = 0 and 0.5 with r = 0.5)
  w.right = 69.0;
  w.bottom = 0.1;
  w.top = 1e9;
  w.k = 3.0;
  w.active = wall_left | wall_right | wall_bottom | wall_top;
  return w;
}

// Serial per-bond reference, written independently of the kernels.
void reference_forces(const Lattice& L, const Walls& w, const BodyForce& g, std::vector<real>& fx,
                      std::vector<real>& fy) {
  const auto& p = L.particles;
  const auto& b = L.bonds;
  fx.assign(p.size(), g.fx);
  fy.assign(p.size(), g.fy);
  for (index_t e = 0; e < b.size(); ++e) {
    const index_t i = b.i[e], j = b.j[e];
    const real dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
    const real len = std::hypot(dx, dy);
    real f = b.k[e] * (len - b.rest[e]);
    if (b.broken[e] && len >= b.rest[e]) f = 0;
    fx[i] += f * dx / len, fy[i] += f * dy / len;
    fx[j] -= f * dx / len, fy[j] -= f * dy / len;
  }
  for (index_t q = 0; q < p.size(); ++q) {
    const real r = p.radius[q];
    if (p.x[q] - r < w.left) fx[q] += w.k * (w.left - (p.x[q] - r));
    if (p.x[q] + r > w.right) fx[q] -= w.k * (p.x[q] + r - w.right);
    if (p.y[q] - r < w.bottom) fy[q] += w.k * (w.bottom - (p.y[q] - r));
    if (p.y[q] + r > w.top) fy[q] -= w.k * (p.y[q] + r - w.top);
    fx[q] += p.fext_x[q];
    fy[q] += p.fext_y[q];
  }
}

TEST(LatticeForces, MatchSerialReferenceAndAreThreadIndependent) {
  Lattice L = random_lattice(3);
  const Walls w = test_walls();
  const BodyForce g{0.0, -2e-4};
  std::vector<real> rx, ry;
  reference_forces(L, w, g, rx, ry);
  auto p = L.particles.view();
  lattice_forces(Serial{}, p, L.bonds.view(), L.bonds.incidence(), w, g);
  const std::vector<real> sx = L.particles.fx, sy = L.particles.fy;
  for (index_t q = 0; q < p.n; ++q) {
    ASSERT_NEAR(sx[q], rx[q], 1e-13) << q;
    ASSERT_NEAR(sy[q], ry[q], 1e-13) << q;
  }
  std::vector<real> two_pass_1;
  for (int threads : {1, 2}) {
    set_thread_count(threads);
    lattice_forces(Threads{0}, p, L.bonds.view(), L.bonds.incidence(), w, g);
    for (index_t q = 0; q < p.n; ++q) {
      ASSERT_EQ(L.particles.fx[q], sx[q]) << threads;
      ASSERT_EQ(L.particles.fy[q], sy[q]) << threads;
    }
    // two-pass form (per-bond pass + CSR gather) agrees with the fused gather to rounding
    // (FMA contraction differs between the two forms), and is itself thread-independent
    std::vector<real> scale(L.bonds.size());
    bond_forces(Threads{0}, p, L.bonds.view(), scale.data());
    gather_bond_forces(Threads{0}, p, L.bonds.view(), L.bonds.incidence(), scale.data(), w, g);
    std::vector<real> tx = L.particles.fx, ty = L.particles.fy;
    for (index_t q = 0; q < p.n; ++q) {
      ASSERT_NEAR(tx[q], sx[q], 1e-14 * (1 + std::fabs(sx[q]))) << "two-pass " << q;
      ASSERT_NEAR(ty[q], sy[q], 1e-14 * (1 + std::fabs(sy[q]))) << "two-pass " << q;
    }
    if (threads == 1) two_pass_1 = tx;
    else EXPECT_EQ(tx, two_pass_1);
  }
  set_thread_count(0);
  const real m1 = max_free_force(Serial{}, p), m2 = max_free_force(Threads{0}, p);
  EXPECT_EQ(m1, m2);
  EXPECT_GT(m1, 0);
}

// cg's preconditioner with the springs' diagonal cached once per relaxation gives the same
// bits as walking every particle's bonds: intact particles read the cache, particles with a
// broken bond (in contact or not) still walk theirs, fixed ones get z = 0; walls add on top.
// Serial, 1 and 2 threads; three reduction blocks.
TEST(LatticeForces, CachedSpringDiagonalPreconditionsWithTheSameBits) {
  Lattice L = random_lattice(5);
  for (index_t q = 0; q < L.particles.size(); q += 13) L.particles.flags[q] |= particle_fixed;
  const Walls w = test_walls();
  auto p = L.particles.view();
  const auto b = L.bonds.view();
  const auto inc = L.bonds.incidence();
  lattice_forces(Serial{}, p, b, inc, w, BodyForce{});
  std::vector<real> diag(p.n);
  spring_diagonal(Serial{}, b, inc, diag.data());
  index_t cached = 0, walked = 0;
  for (real d : diag) (d >= 0 ? cached : walked) += 1;
  ASSERT_GT(cached, p.n / 10);  // both paths are exercised
  ASSERT_GT(walked, p.n / 10);
  ASSERT_GT(p.n, 2 * reduce_block);
  std::vector<real> sx(p.n, 0.5), sy(p.n, -0.25);
  for (index_t q = 0; q < p.n; ++q) sx[q] += 1e-3 * q;  // old z differs from particle to particle
  std::vector<real> ax = sx, ay = sy;
  const auto da = precondition(Serial{}, p, b, inc, w, 1e-12, ax.data(), ay.data());
  EXPECT_NE(da.new_z, 0);
  EXPECT_NE(da.old_z, 0);
  EXPECT_EQ(ax[13], 0);
  for (int threads : {0, 1, 2}) {  // 0: Serial
    set_thread_count(threads);
    for (const real* cache : std::initializer_list<const real*>{nullptr, diag.data()}) {
      SCOPED_TRACE(testing::Message() << threads << " threads, " << (cache ? "cached" : "walked"));
      std::vector<real> bx = sx, by = sy;
      const auto db = threads == 0 ? precondition(Serial{}, p, b, inc, w, 1e-12, bx.data(),
                                                  by.data(), cache)
                                   : precondition(Threads{0}, p, b, inc, w, 1e-12, bx.data(),
                                                  by.data(), cache);
      EXPECT_EQ(ax, bx);
      EXPECT_EQ(ay, by);
      EXPECT_EQ(std::bit_cast<std::uint64_t>(da.new_z), std::bit_cast<std::uint64_t>(db.new_z));
      EXPECT_EQ(std::bit_cast<std::uint64_t>(da.old_z), std::bit_cast<std::uint64_t>(db.old_z));
    }
  }
  set_thread_count(0);
}

#if HF_SIMD4
// The ranges the vector passes below run on: whole, starting and ending off a vector, one
// particle.
std::vector<std::pair<index_t, index_t>> vector_test_ranges(index_t n) {
  return {{0, n}, {3, n - 5}, {17, 18}};
}

// The preconditioner in vectors (cg_passes_simd4.hpp; what precondition runs in double
// with the springs' diagonal) against precondition_particle folded particle by particle:
// the same z and the same sums, bit for bit, in four and eight lanes, with and without walls,
// with kmin below and above the diagonal, on ranges that start and end off a vector.
TEST(LatticeForces, VectorPreconditionerGivesTheScalarBits) {
  Lattice L = random_lattice(7);
  for (index_t e = 0; e < L.bonds.size(); ++e) L.bonds.broken[e] = e % 211 == 0;
  for (index_t q = 0; q < L.particles.size(); q += 13) L.particles.flags[q] |= particle_fixed;
  auto p = L.particles.view();
  const auto b = L.bonds.view();
  const auto inc = L.bonds.incidence();
  lattice_forces(Serial{}, p, b, inc, test_walls(), BodyForce{});
  std::vector<real> diag(p.n);
  spring_diagonal(Serial{}, b, inc, diag.data());
  index_t intact_runs = 0;  // runs of eight without a broken spring: the vector path
  for (index_t q = 0; q + 8 <= p.n; q += 8)
    intact_runs += std::all_of(&diag[q], &diag[q] + 8, [](real d) { return d >= 0; });
  ASSERT_GT(intact_runs, p.n / 16);
  ASSERT_LT(intact_runs, p.n / 8);  // and some walk their springs
  std::vector<real> sx(p.n), sy(p.n);
  for (index_t q = 0; q < p.n; ++q) sx[q] = 0.5 + 1e-3 * q, sy[q] = -0.25 + 1e-4 * q;
  auto bits = [](real v) { return std::bit_cast<std::uint64_t>(v); };
  for (const Walls& w : {Walls{}, test_walls()})
    for (real kmin : {1e-12, 6.0}) {  // 6: the floor taken by about half of the particles
      for (const auto& [lo, hi] : vector_test_ranges(p.n)) {
        SCOPED_TRACE(testing::Message() << "walls " << w.active << " kmin " << kmin << " range "
                                        << lo << " " << hi);
        std::vector<real> rx = sx, ry = sy;
        PreconditionDots<real> ref{};
        for (index_t q = lo; q < hi; ++q) {
          const auto d = precondition_particle(p, b, inc, w, kmin, rx.data(), ry.data(),
                                               diag.data(), q);
          ref = q == lo ? d : PreconditionPlus{}(ref, d);
        }
        auto check = [&](auto lanes) {
          std::vector<real> vx = sx, vy = sy;
          const auto d = simd4::precondition_range<decltype(lanes)::value>(
              p, b, inc, w, kmin, vx.data(), vy.data(), diag.data(), lo, hi);
          EXPECT_EQ(vx, rx) << decltype(lanes)::value << " lanes";
          EXPECT_EQ(vy, ry) << decltype(lanes)::value << " lanes";
          EXPECT_EQ(bits(d.new_z), bits(ref.new_z)) << decltype(lanes)::value << " lanes";
          EXPECT_EQ(bits(d.old_z), bits(ref.old_z)) << decltype(lanes)::value << " lanes";
        };
        check(std::integral_constant<int, 4>{});
#if HF_SIMD8
        check(std::integral_constant<int, 8>{});
#endif
      }
    }
}

// max |F| with F . d after the stencil force (free_max_dot_range) and the direction update
// (update_direction_range) in vectors against free_max_dot and update_direction_at folded
// particle by particle: the same d and sums, bit for bit, in four and eight lanes. A NaN
// force where a fold starts is where an order of the maxima other than the scalar fold's
// would show (the fold keeps a NaN it starts with and drops one met later).
TEST(LatticeForces, VectorMaxDotAndDirectionUpdateGiveTheScalarBits) {
  Lattice L = random_lattice(8);
  for (index_t q = 0; q < L.particles.size(); q += 13) L.particles.flags[q] |= particle_fixed;
  auto p = L.particles.view();
  lattice_forces(Serial{}, p, L.bonds.view(), L.bonds.incidence(), test_walls(), BodyForce{});
  p.fx[3] = std::nan("");  // a free particle's force, first of the range {3, n - 5}
  std::vector<real> zx(p.n), zy(p.n), dx(p.n), dy(p.n);
  for (index_t q = 0; q < p.n; ++q) {
    zx[q] = std::sin(0.3 * q), zy[q] = std::cos(0.7 * q);
    dx[q] = 0.1 * std::cos(1.1 * q), dy[q] = -0.2 * std::sin(0.9 * q);
  }
  auto bits = [](real v) { return std::bit_cast<std::uint64_t>(v); };
  for (const auto& [lo, hi] : vector_test_ranges(p.n)) {
    SCOPED_TRACE(testing::Message() << "range " << lo << " " << hi);
    MaxDot<real> ref_fd{}, ref_ud{};
    std::vector<real> rx = dx, ry = dy;
    for (index_t q = lo; q < hi; ++q) {
      const auto a = free_max_dot(p, dx.data(), dy.data(), q);
      const auto c = update_direction_at(p, zx.data(), zy.data(), 0.37, rx.data(), ry.data(), q);
      ref_fd = q == lo ? a : MaxDotJoin{}(ref_fd, a);
      ref_ud = q == lo ? c : MaxDotJoin{}(ref_ud, c);
    }
    auto check = [&](auto lanes) {
      constexpr int W = decltype(lanes)::value;
      const auto fd = simd4::free_max_dot_range<W>(p, dx.data(), dy.data(), lo, hi);
      EXPECT_EQ(bits(fd.max), bits(ref_fd.max)) << W << " lanes";
      EXPECT_EQ(bits(fd.dot), bits(ref_fd.dot)) << W << " lanes";
      std::vector<real> vx = dx, vy = dy;
      const auto ud = simd4::update_direction_range<W>(p, zx.data(), zy.data(), 0.37, vx.data(),
                                                       vy.data(), lo, hi);
      EXPECT_EQ(bits(ud.max), bits(ref_ud.max)) << W << " lanes";
      EXPECT_EQ(bits(ud.dot), bits(ref_ud.dot)) << W << " lanes";
      for (index_t q = 0; q < p.n; ++q) {
        ASSERT_EQ(bits(vx[q]), bits(rx[q])) << W << " lanes, particle " << q;
        ASSERT_EQ(bits(vy[q]), bits(ry[q])) << W << " lanes, particle " << q;
      }
    };
    check(std::integral_constant<int, 4>{});
#if HF_SIMD8
    check(std::integral_constant<int, 8>{});
#endif
  }
}

// The stress sums in vectors (simd4::stress_means_range, what stress_invariant_sums runs in
// double) against particle_stress_means folded particle by particle: the same sums, bit for
// bit, with and without walls, with broken bonds in tension and in compression and one bond
// whose ends coincide, on ranges that start and end off a vector; and stress_invariant_sums
// on one and two threads against the stored field's invariants summed in the same blocks.
TEST(LatticeStress, VectorStressSumsGiveTheScalarBits) {
  Lattice L = random_lattice(11);
  auto& pp = L.particles;
  pp.x[201] = pp.x[200], pp.y[201] = pp.y[200];
  const auto p = L.particles.view();
  const auto b = L.bonds.view();
  const auto inc = L.bonds.incidence();
  const real area = 0.5 * kSqrt3, inv_area = 1 / area;
  auto bits = [](real v) { return std::bit_cast<std::uint64_t>(v); };
  for (const Walls& w : {Walls{}, test_walls()}) {
    for (const auto& [lo, hi] : vector_test_ranges(p.n)) {
      SCOPED_TRACE(testing::Message() << "walls " << w.active << ", range " << lo << " " << hi);
      StressMeans<real> ref{};
      for (index_t q = lo; q < hi; ++q) {
        const auto v = particle_stress_means(p, b, inc, w, inv_area, q);
        ref = q == lo ? v : StressMeansPlus{}(ref, v);
      }
      const auto got = simd4::stress_means_range(p, b, inc, w, inv_area, lo, hi);
      EXPECT_EQ(bits(got.mean), bits(ref.mean));
      EXPECT_EQ(bits(got.differential), bits(ref.differential));
    }
    StressField st;
    for (auto* v : {&st.sxx, &st.syy, &st.sxy, &st.mean, &st.differential, &st.angle})
      v->resize(p.n);
    particle_stress(Serial{}, p, b, inc, w, area, st.view());
    stress_invariants(Serial{}, st.view(), st.mean.data(), st.differential.data(),
                      st.angle.data());
    StressMeans<real> field{};
    for (index_t lo = 0; lo < p.n; lo += reduce_block) {
      StressMeans<real> block{st.mean[lo], st.differential[lo]};
      for (index_t q = lo + 1; q < std::min(p.n, lo + reduce_block); ++q)
        block = StressMeansPlus{}(block, StressMeans<real>{st.mean[q], st.differential[q]});
      field = StressMeansPlus{}(field, block);
    }
    EXPECT_NE(field.differential, 0.0);
    for (int t : {1, 2}) {
      set_thread_count(t);
      const auto sums = stress_invariant_sums(Threads{0}, p, b, inc, w, area);
      EXPECT_EQ(bits(sums.mean), bits(field.mean)) << t << " threads";
      EXPECT_EQ(bits(sums.differential), bits(field.differential)) << t << " threads";
    }
    set_thread_count(0);
  }
}

// The per-bond passes in vectors (bond_lanes_simd4.hpp; what bond_forces and
// bond_strength_ratio run in double) against bond_scale and bond_strength_ratio_at bond by
// bond: the same bits in four and eight lanes, on ranges that start and end off a vector,
// with broken bonds in tension and in compression, random strengths, and one bond whose ends
// coincide (scale 0, not the division's 0 / 0). Bonds outside the range stay untouched.
TEST(LatticeForces, VectorBondPassesGiveTheScalarBits) {
  Lattice L = random_lattice(9);
  auto& pp = L.particles;
  pp.x[101] = pp.x[100], pp.y[101] = pp.y[100];
  std::mt19937_64 g(10);
  for (auto& f : L.bonds.strength) f = 0.5f + static_cast<float>(g() % 1000) * 1e-3f;
  const auto p = L.particles.view();
  const auto b = L.bonds.view();
  index_t zero = -1, pulled = 0, pushed = 0;
  for (index_t e = 0; e < b.n; ++e) {
    if (b.i[e] == 100 && b.j[e] == 101) zero = e;
    if (b.broken[e]) ++(bond_scale(p, b, e) == 0 ? pulled : pushed);
  }
  ASSERT_GE(zero, 0);
  EXPECT_EQ(bond_scale(p, b, zero), 0.0);
  EXPECT_GT(pulled, 10);
  EXPECT_GT(pushed, 10);
  auto bits = [](real v) { return std::bit_cast<std::uint64_t>(v); };
  for (const auto& [lo, hi] : vector_test_ranges(b.n)) {
    SCOPED_TRACE(testing::Message() << "range " << lo << " " << hi);
    auto check = [&](auto lanes) {
      constexpr int W = decltype(lanes)::value;
      std::vector<real> scale(b.n, -7.0), ratio(b.n, -7.0);
      simd4::bond_scales_range<W>(p, b, scale.data(), lo, hi);
      simd4::strength_ratios_range<W>(p, b, ratio.data(), lo, hi);
      for (index_t e = 0; e < b.n; ++e) {
        const bool in = e >= lo && e < hi;
        ASSERT_EQ(bits(scale[e]), bits(in ? bond_scale(p, b, e) : -7.0)) << W << " lanes, " << e;
        ASSERT_EQ(bits(ratio[e]), bits(in ? bond_strength_ratio_at(p, b, e) : -7.0))
            << W << " lanes, bond " << e;
      }
    };
    check(std::integral_constant<int, 4>{});
#if HF_SIMD8
    check(std::integral_constant<int, 8>{});
#endif
  }
}
#endif

TEST(LatticeForces, BrokenPairsRepelOnlyInCompression) {
  EXPECT_NEAR(bond_tension(0.9, 1.0, 2.0, true), -0.2, 1e-15);  // pushed together: repels
  EXPECT_EQ(bond_tension(1.1, 1.0, 2.0, true), 0.0);             // pulled apart: nothing
  EXPECT_NEAR(bond_tension(1.1, 1.0, 2.0, false), 0.2, 1e-15);   // intact: tension
  EXPECT_NEAR(bond_tension(0.9, 1.0, 2.0, false), -0.2, 1e-15);
}

TEST(LatticeForces, WallsPushInwardByStiffnessTimesOverlap) {  // eq. 3
  Walls w;
  w.left = 0, w.right = 10, w.bottom = 0, w.top = 5, w.k = 4;
  w.active = wall_left | wall_right | wall_bottom | wall_top;
  real fx = 0, fy = 0, kx = 0, ky = 0;
  add_wall_force(w, 0.3, 2.0, 0.5, fx, fy, kx, ky);  // overlaps left by 0.2
  EXPECT_NEAR(fx, 0.8, 1e-15);
  EXPECT_EQ(fy, 0);
  EXPECT_EQ(kx, 4);
  EXPECT_EQ(ky, 0);
  fx = fy = kx = ky = 0;
  add_wall_force(w, 9.8, 4.9, 0.5, fx, fy, kx, ky);  // right by 0.3, top by 0.4
  EXPECT_NEAR(fx, -1.2, 1e-14);
  EXPECT_NEAR(fy, -1.6, 1e-14);
  fx = fy = kx = ky = 0;
  add_wall_force(w, 5.0, 2.0, 0.5, fx, fy, kx, ky);  // inside: nothing
  EXPECT_EQ(fx, 0);
  EXPECT_EQ(fy, 0);
  w.active = 0;
  add_wall_force(w, 0.3, 0.2, 0.5, fx, fy, kx, ky);  // inactive walls do nothing
  EXPECT_EQ(fx, 0);
}

// A uniform strain of the perfect lattice: the interior virial stress is the triangular
// lattice's elastic tensor, lambda = mu = sqrt(3) k / 4: sigma_xx = (lambda + 2 mu) e_xx +
// lambda e_yy, sigma_yy = lambda e_xx + (lambda + 2 mu) e_yy, sigma_xy = 2 mu e_xy
// (linear order; e = 1e-6). Positive = extensional.
TEST(LatticeStress, VirialOfAffineStrainIsTheLatticeElasticTensor) {
  LatticeSpec s;
  s.nx = 12;
  s.ny = 12;
  s.stiffness = 3.0;
  Lattice L = build_lattice(s);
  const real exx = 1e-6, eyy = -0.4e-6, exy = 0.3e-6;
  auto& p = L.particles;
  for (index_t q = 0; q < p.size(); ++q) {
    const real x = p.x[q], y = p.y[q];
    p.x[q] = x + exx * x + exy * y;
    p.y[q] = y + exy * x + eyy * y;
  }
  StressField st;
  st.sxx.resize(p.size()), st.syy.resize(p.size()), st.sxy.resize(p.size());
  particle_stress(Serial{}, p.view(), L.bonds.view(), L.bonds.incidence(), Walls{}, 0.5 * kSqrt3,
                  st.view());
  const real mu = kSqrt3 * s.stiffness / 4, lam = mu;
  const index_t q = 6 * s.nx + 6;
  EXPECT_NEAR(st.sxx[q], (lam + 2 * mu) * exx + lam * eyy, 1e-11);
  EXPECT_NEAR(st.syy[q], lam * exx + (lam + 2 * mu) * eyy, 1e-11);
  EXPECT_NEAR(st.sxy[q], 2 * mu * exy, 1e-11);
  EXPECT_GT(st.sxx[q], 0);  // extension is positive
}

TEST(LatticeStress, PrincipalStresses) {
  const auto ps = principal_stress(3.0, 1.0, 1.0);  // eigenvalues 2 +- sqrt(2)
  EXPECT_NEAR(ps.s1, 2 + std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(ps.s2, 2 - std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(ps.mean, 2.0, 1e-14);
  EXPECT_NEAR(ps.differential, 2 * std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(ps.angle, M_PI / 8, 1e-14);  // tan(2 theta) = 2 sxy / (sxx - syy) = 1
  std::vector<real> sxx{3.0}, syy{1.0}, sxy{1.0}, mean(1), diff(1), ang(1);
  stress_invariants(Serial{}, StressView{sxx.data(), syy.data(), sxy.data(), 1}, mean.data(),
                    diff.data(), ang.data());
  EXPECT_EQ(mean[0], ps.mean);
  EXPECT_EQ(diff[0], ps.differential);
  EXPECT_EQ(ang[0], ps.angle);
  const auto iso = principal_stress(-1.0, -1.0, 0.0);
  EXPECT_EQ(iso.differential, 0.0);
  EXPECT_EQ(iso.mean, -1.0);
}

TEST(Colouring, TriangularLatticeGetsThreeValidColours) {
  for (auto o : {LatticeOrientation::rows, LatticeOrientation::columns}) {
    SCOPED_TRACE(o == LatticeOrientation::rows ? "rows" : "columns");
    const Lattice L = lattice_in_box(100, 1.0, 1.0, 1, 1e300, o);
    const Colouring c = colour_bond_graph(L.bonds, L.particles.size());
    EXPECT_EQ(c.colours, 3);
    EXPECT_TRUE(is_valid_colouring(c, L.bonds));
    EXPECT_EQ(c.first.back(), L.particles.size());
    for (index_t k = 0; k < c.colours; ++k)
      for (index_t m = c.first[k] + 1; m < c.first[k + 1]; ++m)
        EXPECT_LT(c.members[m - 1], c.members[m]);
  }
}

TEST(Colouring, AnyBondListIsColouredValidly) {
  // a lattice plus random long-range bonds: not 3-colourable in general, still valid
  LatticeSpec s;
  s.nx = 20;
  s.ny = 20;
  Lattice L = build_lattice(s);
  std::mt19937_64 g(5);
  for (int k = 0; k < 300; ++k) {
    const index_t a = g() % 400, b = g() % 400;
    if (a != b) L.bonds.add(a, b, 1, 1, 1);
  }
  L.bonds.build_incidence(L.particles.size());
  const Colouring c = colour_bond_graph(L.bonds, L.particles.size());
  EXPECT_TRUE(is_valid_colouring(c, L.bonds));
  Colouring bad = c;
  bad.colour[L.bonds.j[0]] = bad.colour[L.bonds.i[0]];
  EXPECT_FALSE(is_valid_colouring(bad, L.bonds));
}

TEST(StrengthDisorder, UniformIsSeededBoundedAndRestorable) {
  Lattice A = lattice_in_box(50, 1.0, 1.0), B = lattice_in_box(50, 1.0, 1.0);
  StrengthDisorder d;
  d.mean = 2.0;
  d.delta = 0.6;
  d.seed = 99;
  StrengthRng ra(d.seed), rb(d.seed);
  assign_strengths(A.bonds, d, ra);
  assign_strengths(B.bonds, d, rb);
  EXPECT_EQ(A.bonds.strength, B.bonds.strength);
  real lo = 1e300, hi = 0, mean = 0;
  for (const real f : A.bonds.strength) lo = std::min(lo, f), hi = std::max(hi, f), mean += f;
  mean /= A.bonds.size();
  EXPECT_GE(lo, 2.0 * 0.4);
  EXPECT_LT(hi, 2.0 * 1.6);
  EXPECT_LT(lo, 2.0 * 0.41);
  EXPECT_GT(hi, 2.0 * 1.59);
  EXPECT_NEAR(mean, 2.0, 0.02);
  // state round trip continues the identical sequence
  const std::string st = ra.state();
  StrengthRng rc;
  rc.set_state(st);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(ra.uniform01(), rc.uniform01());
  (void)ra.normal();  // leaves a spare deviate in the state
  rc.set_state(ra.state());
  for (int k = 0; k < 5; ++k) EXPECT_EQ(ra.normal(), rc.normal());
  EXPECT_THROW(rc.set_state("not a state"), std::invalid_argument);
  // portable: the first draw of mt19937_64(99) mapped to [0, 1) by the top 53 bits
  StrengthRng rd(99);
  std::mt19937_64 ref(99);
  EXPECT_EQ(rd.uniform01(), static_cast<real>(ref() >> 11) * 0x1.0p-53);
}

TEST(StrengthDisorder, NormalHasItsMeanAndSigma) {
  const Lattice L0 = lattice_in_box(100, 1.0, 1.0);
  BondStore b = L0.bonds;
  StrengthDisorder d;
  d.distribution = StrengthDistribution::normal;
  d.mean = 5.0;
  d.sigma = 0.5;
  StrengthRng r(1);
  assign_strengths(b, d, r);
  real m = 0, v = 0;
  for (const real f : b.strength) m += f;
  m /= b.size();
  for (const real f : b.strength) v += (f - m) * (f - m);
  v /= b.size() - 1;
  EXPECT_NEAR(m, 5.0, 0.01);
  EXPECT_NEAR(std::sqrt(v), 0.5, 0.01);
}

template <class F>
void expect_refused(F f, const std::string& name) {
  try {
    f();
    ADD_FAILURE() << "accepted bad " << name;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

TEST(Validation, BadParametersAreRefusedWithTheirName) {
  Lattice L = lattice_in_box(10, 1.0, 1.0);
  auto with = [&](auto change) {
    return [&L, change] {
      MechanicsParams m;
      change(m);
      Mechanics mech(L.particles, L.bonds, m);
    };
  };
  expect_refused(with([](MechanicsParams& m) { m.tolerance = 0; }), "tolerance");
  expect_refused(with([](MechanicsParams& m) { m.tolerance = -1e-8; }), "tolerance");
  expect_refused(with([](MechanicsParams& m) { m.omega = 2.0; }), "omega");
  expect_refused(with([](MechanicsParams& m) { m.omega = 0.0; }), "omega");
  expect_refused(with([](MechanicsParams& m) { m.max_iterations = 0; }), "max_iterations");
  expect_refused(with([](MechanicsParams& m) { m.wall_stiffness = -1; }), "wall_stiffness");
  expect_refused(with([](MechanicsParams& m) { m.step_cap = 0; }), "step_cap");
  expect_refused(with([](MechanicsParams& m) { m.gravity = -9.81; }), "gravity");
  expect_refused(with([](MechanicsParams& m) {
                   m.gravity = 9.81, m.solid_density = 900, m.fluid_density = 1000;
                 }),
                 "solid_density");
  expect_refused(with([](MechanicsParams& m) { m.thickness = 0; }), "thickness");
  expect_refused(with([](MechanicsParams& m) {
                   m.walls[3].active = true, m.walls[3].servo = true, m.walls[3].stress = 1e6;
                 }),
                 "servo");
  // negative spring stiffness, refused before any work
  L.bonds.k[3] = -1;
  expect_refused([&] { Mechanics m(L.particles, L.bonds, MechanicsParams{}); }, "stiffness");
  L.bonds.k[3] = 1;
  Mechanics ok(L.particles, L.bonds, MechanicsParams{});
  StrengthDisorder d;
  d.delta = 1.0;
  expect_refused([&] { ok.assign_strengths(d); }, "delta");
  d.delta = -0.1;
  expect_refused([&] { ok.assign_strengths(d); }, "delta");
  d = StrengthDisorder{};
  d.mean = 0;
  expect_refused([&] { ok.assign_strengths(d); }, "mean");
  d = StrengthDisorder{};
  d.distribution = StrengthDistribution::normal;
  d.sigma = -1;
  expect_refused([&] { ok.assign_strengths(d); }, "sigma");
  EXPECT_EQ(L.bonds.strength[0], static_cast<float>(1e300));  // nothing was drawn (inf)
}

TEST(MechanicsApi, StiffnessFromYoungsModulusIsEq1) {
  EXPECT_NEAR(spring_stiffness(80e9), 0.5 * kSqrt3 * 80e9, 1.0);
  EXPECT_NEAR(spring_stiffness(10e9, 2.0), kSqrt3 * 10e9, 1.0);
}

TEST(MechanicsApi, WallPresetsAndStateRoundTrip) {
  Lattice L = lattice_in_box(20, 1.0, 1.0);
  MechanicsParams mp;
  Mechanics m(L.particles, L.bonds, mp);
  for (const WallSide s : {WallSide::left, WallSide::right, WallSide::bottom, WallSide::top})
    m.place_wall_at_extent(s);
  const real W0 = m.wall(WallSide::right).position - m.wall(WallSide::left).position;
  const real H0 = m.wall(WallSide::top).position - m.wall(WallSide::bottom).position;
  m.set_pure_shear(1e-2);
  for (int k = 0; k < 10; ++k) m.advance_walls(1.0);
  const real W = m.wall(WallSide::right).position - m.wall(WallSide::left).position;
  const real H = m.wall(WallSide::top).position - m.wall(WallSide::bottom).position;
  EXPECT_NEAR(W, W0 * (1 + 1e-2 * 10), 1e-12);
  EXPECT_NEAR(W * H, W0 * H0, 1e-12);
  EXPECT_LT(H, H0);
  m.set_uniaxial(1e-2);
  const real Hb = m.wall(WallSide::top).position - m.wall(WallSide::bottom).position;
  const real Wb = m.wall(WallSide::right).position - m.wall(WallSide::left).position;
  m.advance_walls(1.0);
  EXPECT_NEAR(m.wall(WallSide::top).position - m.wall(WallSide::bottom).position, Hb * (1 - 1e-2), 1e-12);
  EXPECT_DOUBLE_EQ(m.wall(WallSide::right).position - m.wall(WallSide::left).position, Wb);
  m.set_compression(1e-3);
  EXPECT_LT(m.wall(WallSide::right).velocity, 0);
  EXPECT_GT(m.wall(WallSide::left).velocity, 0);
  StrengthDisorder d;
  m.assign_strengths(d);
  const MechanicsState s = m.state();
  Mechanics other(L.particles, L.bonds, mp);
  other.set_state(s);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(other.state().walls[k].position, s.walls[k].position);
    EXPECT_EQ(other.state().walls[k].velocity, s.walls[k].velocity);
    EXPECT_EQ(other.state().walls[k].active, s.walls[k].active);
  }
  EXPECT_EQ(other.state().rng, s.rng);
  EXPECT_EQ(other.rng().uniform01(), m.rng().uniform01());
  m.advance_walls(2.0);
  other.advance_walls(2.0);
  EXPECT_EQ(other.wall(WallSide::right).position, m.wall(WallSide::right).position);
}

}  // namespace
