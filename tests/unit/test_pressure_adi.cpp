// The fused ADI half-step kernel against an explicit assembly of the same tridiagonal lines
// solved by the generic thomas_lines, on random heterogeneous fields with held nodes, for
// both sweeps and several lockstep widths; the full solver step bit-identical on Serial and
// Threads and on 1 and 2 threads; the coefficient pass (harmonic faces, no-flow faces).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "hydrofrac/core/pressure_grid.hpp"
#include "hydrofrac/core/pressure_solver.hpp"
#include "hydrofrac/kernels/pressure_adi.hpp"
#include "hydrofrac/kernels/thomas.hpp"

namespace {

using namespace hf;

struct ThreadCountGuard {
  explicit ThreadCountGuard(int n) { set_thread_count(n); }
  ~ThreadCountGuard() { set_thread_count(0); }
};

PressureGrid random_grid(index_t nx, index_t ny, unsigned seed) {
  PressureGrid g(nx, ny, 0.01);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (index_t n = 0; n < g.size(); ++n) {
    g.porosity[n] = 0.1 + 0.3 * u(rng);
    g.permeability[n] = 1e-13 * std::pow(10.0, -4 * u(rng));
    g.P[n] = 1e5 * u(rng);
    g.vsx[n] = 1e-9 * (u(rng) - 0.5);
    g.vsy[n] = 1e-9 * (u(rng) - 0.5);
  }
  return g;
}

struct Coeffs {
  std::vector<double> tx, ty, rc, src;
  std::vector<std::uint8_t> fixed;
  PressureCoeffView view(index_t nx, index_t ny, bool node_k) {
    return {tx.data(), ty.data(), rc.data(), src.data(), fixed.data(), nx, ny, node_k};
  }
};

Coeffs coefficients(PressureGrid& g, bool node_k) {
  const auto m = static_cast<std::size_t>(g.size());
  Coeffs c{std::vector<double>(m), std::vector<double>(m), std::vector<double>(m),
           std::vector<double>(m), std::vector<std::uint8_t>(m, 0)};
  std::mt19937 rng(5);
  for (auto& f : c.fixed) f = rng() % 9 == 0 ? static_cast<std::uint8_t>(1 + rng() % 6) : 0;
  std::vector<double> inj(m, 0.0);
  inj[m / 3] = 1e-6;
  PressureCoeffParams<double> p;
  p.node_k = node_k;
  pressure_coefficients(Serial{}, g.view(), p, inj.data(), c.view(g.nx(), g.ny(), node_k));
  return c;
}

// Reference: assemble the lines explicitly (dense loops) and solve with thomas_lines<1>, in
// long double: its rounding is not part of the difference the tests bound.
std::vector<double> reference_sweep(const AdiSweepT<double>& s, const FixedValues<double>& vals,
                                    std::size_t m) {
  using L = long double;
  std::vector<L> lo(m), di(m), up(m), r(m), scratch(2 * s.length);
  for (index_t l = 0; l < s.count; ++l)
    for (index_t k = 0; k < s.length; ++k) {
      const std::ptrdiff_t n = l * s.line_stride + k * s.elem_stride;
      const L wa = (k == 0 || k == s.length - 1) ? 0.5 : 1.0;
      const L wc = (l == 0 || l == s.count - 1) ? 0.5 : 1.0;
      const L te = k + 1 < s.length ? s.t_along[n] : 0.0;
      const L tw = k > 0 ? (s.node_k ? s.t_along[n] : s.t_along[n - s.elem_stride]) : 0.0;
      const L tn = l + 1 < s.count ? s.t_across[n] : 0.0;
      const L ts = l > 0 ? (s.node_k ? s.t_across[n] : s.t_across[n - s.line_stride]) : 0.0;
      const L pn = l + 1 < s.count ? s.p_in[n + s.line_stride] : 0.0;
      const L ps = l > 0 ? s.p_in[n - s.line_stride] : 0.0;
      const L p = s.p_in[n];
      const L hr = L(s.h) * s.rc[n];
      if (s.fixed[n]) {
        lo[n] = 0; up[n] = 0; di[n] = 1; r[n] = vals.v[s.fixed[n]];
        continue;
      }
      lo[n] = -hr * tw / wa;
      up[n] = -hr * te / wa;
      di[n] = 1 + hr * (te + tw) / wa;
      r[n] = p + s.theta * hr / wc * (tn * (pn - p) - ts * (p - ps)) + L(s.hs) * s.src[n];
    }
  for (index_t l = 0; l < s.count; ++l) {
    const std::ptrdiff_t o = l * s.line_stride;
    thomas_lines<1>(1, s.length, 0, s.elem_stride, lo.data() + o, di.data() + o, up.data() + o,
                    r.data() + o, scratch.data());
  }
  return std::vector<double>(r.begin(), r.end());
}

template <int W, class Space>
std::vector<double> fused_sweep(Space sp, AdiSweepT<double> s, const FixedValues<double>& vals,
                                std::size_t m, index_t slots) {
  std::vector<double> out(m, -1.0), scratch(adi_scratch_size<W>(s, slots));
  for (std::size_t q = 0; q < m; ++q)
    if (s.fixed[q]) out[q] = vals.v[s.fixed[q]];
  s.p_out = out.data();
  adi_half_step<W>(sp, s, scratch.data(), slots);
  return out;
}

double max_rel(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0, s = 0;
  for (std::size_t q = 0; q < a.size(); ++q) {
    e = std::max(e, std::abs(a[q] - b[q]));
    s = std::max(s, std::abs(b[q]));
  }
  return e / s;
}

template <class A, class B>  // any two vectors of doubles (plain or staggered_vector)
bool same_bits(const A& a, const B& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

template <int W>
void check_sweeps(index_t nx, index_t ny, bool node_k, double h, double theta) {
  SCOPED_TRACE(::testing::Message() << "W=" << W << " " << nx << "x" << ny
                                    << (node_k ? " node-K" : " conservative") << " h=" << h);
  PressureGrid g = random_grid(nx, ny, 3);
  Coeffs c = coefficients(g, node_k);
  const auto m = static_cast<std::size_t>(g.size());
  for (int dir = 0; dir < 2; ++dir) {
    const PressureCoeffView cv = c.view(nx, ny, node_k);
    AdiSweepT<double> s = dir == 0 ? adi_sweep_x(cv, static_cast<const double*>(g.P.data()), static_cast<double*>(nullptr))
                                   : adi_sweep_y(cv, static_cast<const double*>(g.P.data()), static_cast<double*>(nullptr));
    FixedValues<double> vals;
    for (int k = 1; k < 7; ++k) vals.v[k] = 1e4 * k;
    s.h = h; s.theta = theta; s.hs = h;
    const auto ref = reference_sweep(s, vals, m);
    const auto xs = fused_sweep<W>(Serial{}, s, vals, m, 3);
    EXPECT_LT(max_rel(xs, ref), 1e-12) << "direction " << dir;
    Threads th;
    th.min_parallel = 0;
    std::vector<double> x1, x2;
    { ThreadCountGuard gd(1); x1 = fused_sweep<W>(th, s, vals, m, 5); }
    { ThreadCountGuard gd(2); x2 = fused_sweep<W>(th, s, vals, m, 5); }
    EXPECT_TRUE(same_bits(x1, x2)) << "1 vs 2 threads, direction " << dir;
    EXPECT_TRUE(same_bits(xs, x1)) << "Serial vs Threads, direction " << dir;
    // The lockstep width (four-lane vectors for W = 4, 8, 16, scalar chains otherwise) does
    // not change the bits either.
    EXPECT_TRUE(same_bits(xs, fused_sweep<1>(Serial{}, s, vals, m, 3))) << "W vs 1, " << dir;
  }
}

TEST(AdiHalfStep, MatchesAssembledThomasReference) {
  for (double h : {1e-6, 1e-3, 10.0}) {
    check_sweeps<1>(23, 17, false, h, 1.0);
    check_sweeps<4>(23, 17, true, h, 1.0);
    check_sweeps<8>(40, 33, false, h, 0.0);
    check_sweeps<16>(19, 45, false, h, 1.0);
  }
  // Lines of 512: whole 4 KiB, so the scratch pitch is padded by one cache line.
  check_sweeps<8>(512, 11, false, 1e-3, 1.0);
  check_sweeps<4>(9, 2, false, 10.0, 1.0);  // lines of two rows
  // From tridiag_twist_min_unknowns nodes on, the y sweep's lines are eliminated from both ends
  // towards their middle row: odd and even lengths, lines of three rows, three lines.
  for (double h : {1e-3, 10.0}) {
    check_sweeps<8>(70, 65, false, h, 1.0);
    check_sweeps<4>(64, 64, true, h, 1.0);
    check_sweeps<1>(2100, 3, false, h, 0.0);
    check_sweeps<8>(3, 2100, false, h, 1.0);
  }
}

TEST(AdiHalfStep, LinesOfOneRow) {
  // The y sweep of row 0 of a grid alone: each node's own equation (length 1).
  PressureGrid g = random_grid(9, 2, 5);
  Coeffs c = coefficients(g, false);
  AdiSweepT<double> s = adi_sweep_y(c.view(9, 2, false), static_cast<const double*>(g.P.data()),
                                    static_cast<double*>(nullptr));
  s.length = 1;
  s.h = 1e-3; s.theta = 1.0; s.hs = 1e-3;
  FixedValues<double> vals;
  EXPECT_EQ(tridiag_meet_row(s.count, s.length), 0);
  EXPECT_LT(max_rel(fused_sweep<1>(Serial{}, s, vals, 9, 3), reference_sweep(s, vals, 9)), 1e-12);
}

// The x sweep's entries pass in explicit vectors of four and (with AVX-512) eight rows gives
// the bits of the loop GCC vectorises (lanes = 1), for every line of random fields with held
// nodes, each operator, lines in the middle both masked (Edge) and not, and lengths that leave
// no interior row, a ragged tail, or none.
template <int lanes>
void check_entries(index_t nx, index_t ny, bool node_k) {
  SCOPED_TRACE(::testing::Message() << "lanes " << lanes << " " << nx << "x" << ny
                                    << (node_k ? " node-K" : " conservative"));
  PressureGrid g = random_grid(nx, ny, 7);
  Coeffs c = coefficients(g, node_k);
  std::vector<double> out(static_cast<std::size_t>(g.size()), -1.0);
  for (std::size_t q = 0; q < out.size(); ++q)
    if (c.fixed[q]) out[q] = 1e4 * c.fixed[q];
  const double* P = g.P.data();
  AdiSweepT<double> s = adi_sweep_x(c.view(nx, ny, node_k), P, out.data());
  s.h = 1e-3; s.theta = 0.7; s.hs = 1e-3;  // theta != 1: fac * hr is rounded
  const auto size = static_cast<std::size_t>(3 * adi_separate_pitch(nx));
  auto entries = [&](auto lanes_tag, auto edge_tag, index_t line) {
    std::vector<double> e(size, 0.0);
    detail::adi_separate_entries<decltype(lanes_tag)::value, decltype(edge_tag)::value>(
        s, line, e.data());
    return e;
  };
  using one = std::integral_constant<int, 1>;
  using many = std::integral_constant<int, lanes>;
  for (index_t l = 0; l < ny; ++l) {
    EXPECT_TRUE(same_bits(entries(one{}, std::true_type{}, l),
                          entries(many{}, std::true_type{}, l)))
        << "masked line " << l;
    if (l > 0 && l + 1 < ny)
      EXPECT_TRUE(same_bits(entries(one{}, std::false_type{}, l),
                            entries(many{}, std::false_type{}, l)))
          << "line " << l;
  }
}

TEST(AdiHalfStep, EntriesInVectorsSameBitsAsTheLoop) {
  for (bool node_k : {false, true})
    for (index_t nx : {2, 3, 10, 40, 515}) {
      check_entries<4>(nx, 9, node_k);
#if HF_SIMD8
      check_entries<8>(nx, 9, node_k);
#endif
    }
}

// The separate-line scratch pitch: at least the length, whole 64-byte lines, an odd number of
// them (so that the 3 W arrays of a group start in distinct sets of a 64-set cache).
TEST(AdiHalfStep, ScratchPitchIsAnOddNumberOfCacheLines) {
  EXPECT_EQ(adi_separate_pitch(512), 520);
  EXPECT_EQ(adi_separate_pitch(4096), 4104);
  EXPECT_EQ(adi_separate_pitch(40), 40);
  for (index_t len = 1; len <= 5000; ++len) {
    const std::ptrdiff_t p = adi_separate_pitch(len);
    ASSERT_GE(p, len);
    ASSERT_LT(p, len + 16);
    ASSERT_EQ(p % 8, 0);
    ASSERT_EQ((p / 8) % 2, 1) << len;
  }
  for (int w = 0; w < 24; ++w)  // eight lines' arrays at 4096: 24 distinct sets
    for (int v = 0; v < w; ++v)
      EXPECT_NE((w * adi_separate_pitch(4096) / 8) % 64, (v * adi_separate_pitch(4096) / 8) % 64);
}

// adi_coefficients_and_x_half_step: the coefficient pass and the x half step in one pass
// over the rows, against pressure_coefficients then adi_half_step, bit for bit: the four
// coefficient arrays and the solution, for each operator, with and without solid velocity
// and injection, at lockstep widths 1, 4 and 8, for several slot and thread counts (rows
// that do not fill the last group, items of one group, more items than groups).
template <int W>
void check_fused_x(index_t nx, index_t ny, bool node_k, bool vel, bool inj) {
  SCOPED_TRACE(::testing::Message() << "W=" << W << " " << nx << "x" << ny << " node_k "
                                    << node_k << " vel " << vel << " inj " << inj);
  PressureGrid g = random_grid(nx, ny, 11);
  GridView gv = g.view();
  if (!vel) gv.vsx = gv.vsy = nullptr;
  const auto m = static_cast<std::size_t>(g.size());
  std::vector<double> injection(m, 0.0);
  injection[m / 2] = 2e-6;
  std::vector<std::uint8_t> fixed(m, 0);
  std::mt19937 rng(7);
  for (auto& f : fixed) f = rng() % 7 == 0 ? static_cast<std::uint8_t>(1 + rng() % 5) : 0;
  PressureCoeffParams<double> p;
  p.node_k = node_k;
  const double* inj_p = inj ? injection.data() : nullptr;
  auto run = [&](auto space, bool fused, index_t slots) {
    std::vector<double> out(5 * m, -1.0), scratch(adi_scratch_size<W>(ny, nx, nx, slots));
    const PressureCoeffView c{out.data(), out.data() + m, out.data() + 2 * m,
                              out.data() + 3 * m, fixed.data(), nx, ny, node_k};
    double* p_out = out.data() + 4 * m;
    for (std::size_t q = 0; q < m; ++q)
      if (fixed[q]) p_out[q] = 1e4 * fixed[q];
    AdiSweepT<double> s = adi_sweep_x(c, static_cast<const double*>(g.P.data()), p_out);
    s.h = 0.3; s.theta = 1; s.hs = 0.3;
    if (fused) {
      adi_coefficients_and_x_half_step<W>(space, gv, p, inj_p, c, s, scratch.data(), slots);
    } else {
      pressure_coefficients(space, gv, p, inj_p, c);
      adi_half_step<W>(space, s, scratch.data(), slots);
    }
    return out;
  };
  const auto ref = run(Serial{}, false, 3);
  for (index_t slots : {1, 2, 5, 64}) {
    EXPECT_TRUE(same_bits(run(Serial{}, true, slots), ref)) << "Serial, slots " << slots;
    Threads th;
    th.min_parallel = 0;
    for (int t : {1, 2}) {
      ThreadCountGuard gd(t);
      EXPECT_TRUE(same_bits(run(th, true, slots), ref)) << t << " threads, slots " << slots;
    }
  }
}

TEST(AdiCoefficientsAndXHalfStep, SameBitsAsTheSeparatePasses) {
  for (bool node_k : {false, true})
    for (bool vel : {false, true})
      for (bool inj : {false, true}) {
        check_fused_x<1>(23, 17, node_k, vel, inj);
        check_fused_x<4>(23, 17, node_k, vel, inj);
        check_fused_x<8>(40, 33, node_k, vel, inj);
      }
  check_fused_x<4>(64, 64, false, true, false);
  check_fused_x<4>(5, 2, false, true, true);   // one group: a single work item
  check_fused_x<4>(9, 3, true, false, false);  // fewer rows than W
}

TEST(PressureCoefficients, HarmonicFacesAndNoFlowEdges) {
  PressureGrid g = random_grid(7, 5, 9);
  Coeffs c = coefficients(g, false);
  const double mu = 1e-3, beta = 4.5e-10, dx = 0.01;
  for (index_t j = 0; j < 5; ++j)
    for (index_t i = 0; i < 7; ++i) {
      const index_t n = g.node(i, j);
      if (i + 1 < 7) {
        const double ka = g.permeability[n], kb = g.permeability[n + 1];
        const double expect = (1 + beta * 0.5 * (g.P[n] + g.P[n + 1])) * 2 * ka * kb / (ka + kb) / (mu * dx * dx);
        EXPECT_NEAR(c.tx[n], expect, 1e-14 * expect);
      } else {
        EXPECT_EQ(c.tx[n], 0.0);
      }
      if (j + 1 == 5) { EXPECT_EQ(c.ty[n], 0.0); }
      EXPECT_NEAR(c.rc[n], 1 / (g.porosity[n] * beta), 1e-6);
    }
  // Zero permeability on both sides: a closed face, not a NaN.
  g.permeability[g.node(2, 2)] = 0;
  g.permeability[g.node(3, 2)] = 0;
  Coeffs z = coefficients(g, false);
  EXPECT_EQ(z.tx[g.node(2, 2)], 0.0);
}

TEST(PressureSolver, StepBitIdenticalOnOneAndTwoThreads) {
  auto run = [](int threads) {
    ThreadCountGuard gd(threads);
    PressureGrid g = random_grid(150, 130, 21);  // above the parallel threshold
    Sources src;
    src.injection.push_back({0.5, 0.6, 0.03, 1e-9});
    src.held.push_back({1.0, 0.3, 0.0, 1e6, 0.0});
    BoundaryConditions bc;
    bc.west = SideBC::dirichlet(1e5, 10.0);
    bc.north = SideBC::dirichlet(0.0);
    PressureSolverOptions opt;
    opt.slots = 7;
    PressureSolver solver(FluidParams{}, bc, src, opt);
    for (int s = 0; s < 6; ++s) solver.step(g.view(), 30.0, 30.0 * s);
    return g.P;
  };
  const auto a = run(1), b = run(2);
  EXPECT_TRUE(same_bits(a, b));
}

TEST(PressureSolver, SubstepsEqualRepeatedSteps) {
  auto run = [](int substeps, int calls) {
    PressureGrid g = random_grid(30, 20, 4);
    BoundaryConditions bc;
    bc.east = SideBC::dirichlet(2e5, 1e3);
    PressureSolverOptions opt;
    opt.scheme = AdiScheme::peaceman_rachford;
    opt.substeps = substeps;
    PressureSolver solver(FluidParams{}, bc, {}, opt);
    const double dt = 80.0 / calls;
    for (int s = 0; s < calls; ++s) solver.step(g.view(), dt, s * dt);
    return g.P;
  };
  const auto a = run(4, 1), b = run(1, 4);
  for (std::size_t q = 0; q < a.size(); ++q) EXPECT_NEAR(a[q], b[q], 1e-9 * 2e5);
}

}  // namespace
