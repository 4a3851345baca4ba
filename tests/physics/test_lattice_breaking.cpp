// The breaking loop (SPEC.md section 2, "Breaking loop"): a plate with a central
// horizontal pre-crack pulled apart vertically. Breaking must start at the crack tips
// (stress concentration), and both `single` (the paper's quasi-static avalanche) and
// `batch` must end in a state with no intact spring over its strength.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "hydrofrac/core/lattice_builder.hpp"
#include "hydrofrac/core/mechanics.hpp"
#include "hydrofrac/exec/exec.hpp"

namespace {

using namespace hf;
constexpr real kH = 0.8660254037844386;

struct Plate {
  Lattice L;
  real tip_left_x = 0, tip_right_x = 0, crack_y = 0;
};

// 40 x 46 lattice, two rows fixed at top and bottom, the top ones lifted by strain * height;
// the bonds between rows 22 and 23 with midpoints within 6 a of the centre are broken.
Plate make_plate(real strain) {
  Plate P;
  LatticeSpec s;
  s.nx = 40;
  s.ny = 46;
  P.L = build_lattice(s);
  auto& p = P.L.particles;
  auto& b = P.L.bonds;
  const real height = (s.ny - 1) * kH;
  for (index_t q = 0; q < p.size(); ++q) {
    const index_t j = q / s.nx;
    if (j <= 1 || j >= s.ny - 2) p.flags[q] |= particle_fixed;
    if (j >= s.ny - 2) p.y[q] += strain * height;
  }
  const real cx = 0.5 * (s.nx - 0.5);
  P.crack_y = 22.5 * kH;
  P.tip_left_x = cx - 6;
  P.tip_right_x = cx + 6;
  for (index_t e = 0; e < b.size(); ++e) {
    const index_t ji = b.i[e] / s.nx, jj = b.j[e] / s.nx;
    const real mx = 0.5 * (p.x[b.i[e]] + p.x[b.j[e]]);
    if (ji == 22 && jj == 23 && std::fabs(mx - cx) <= 6) {
      b.broken[e] = 1;
      p.flags[b.i[e]] |= particle_has_broken;
      p.flags[b.j[e]] |= particle_has_broken;
    }
  }
  return P;
}

real distance_to_tip(const Plate& P, real x, real y) {
  return std::min(std::hypot(x - P.tip_left_x, y - P.crack_y), std::hypot(x - P.tip_right_x, y - P.crack_y));
}

// Strength chosen from the elastic solution: above every far-field tension, below the tips'.
real pick_strength(real strain, real* tip_over_far) {
  Plate P = make_plate(strain);
  std::fill(P.L.bonds.strength.begin(), P.L.bonds.strength.end(), 1.0f);  // ratio = tension
  MechanicsParams mp;
  mp.tolerance = 1e-10;
  Mechanics m(P.L.particles, P.L.bonds, mp);
  EXPECT_TRUE(m.relax().converged);
  const auto& ratio = m.strength_ratios();
  real far = 0, tip = 0;
  const auto& p = P.L.particles;
  for (index_t e = 0; e < P.L.bonds.size(); ++e) {
    const real t = ratio[e];
    const real mx = 0.5 * (p.x[P.L.bonds.i[e]] + p.x[P.L.bonds.j[e]]);
    const real my = 0.5 * (p.y[P.L.bonds.i[e]] + p.y[P.L.bonds.j[e]]);
    if (distance_to_tip(P, mx, my) > 8) far = std::max(far, t);
    tip = std::max(tip, t);
  }
  *tip_over_far = tip / far;
  return 1.3 * far;
}

void run_mode(BreakMode mode) {
  const real strain = 1e-3;
  real concentration = 0;
  const real mean = pick_strength(strain, &concentration);
  ASSERT_GT(concentration, 1.5) << "the crack must concentrate stress at its tips";
  Plate P = make_plate(strain);
  MechanicsParams mp;
  mp.tolerance = 1e-10;
  mp.break_mode = mode;
  Mechanics m(P.L.particles, P.L.bonds, mp);
  StrengthDisorder d;
  d.mean = mean;
  d.delta = 0.05;
  d.seed = 42;
  m.assign_strengths(d);
  const BreakReport r = m.break_and_relax(7);
  ASSERT_TRUE(r.converged);
  EXPECT_FALSE(r.limit_reached);
  ASSERT_FALSE(r.events.empty());
  // first round: at the tips only
  for (const BreakEvent& e : r.events) {
    if (e.round != 0) break;
    EXPECT_LT(distance_to_tip(P, e.x, e.y), 2.5) << "first break far from a tip at " << e.x << ", " << e.y;
    EXPECT_GT(e.ratio, 1.0);
    EXPECT_EQ(e.step, 7);
    EXPECT_GE(e.angle, 0.0);
    EXPECT_LT(e.angle, M_PI);
  }
  if (mode == BreakMode::single) {
    for (std::size_t k = 0; k < r.events.size(); ++k) EXPECT_EQ(r.events[k].round, static_cast<index_t>(k));
  }
  // no intact spring over strength at the end
  const auto& ratio = m.strength_ratios();
  for (index_t e = 0; e < P.L.bonds.size(); ++e)
    if (!P.L.bonds.broken[e]) ASSERT_LE(ratio[e], 1.0) << "bond " << e;
  for (const BreakEvent& e : r.events) {
    ASSERT_TRUE(P.L.bonds.broken[e.bond]);
    EXPECT_TRUE(P.L.particles.flags[P.L.bonds.i[e.bond]] & particle_has_broken);
  }
  // cracks grow from the tips roughly along the pre-crack plane (mode I)
  real dy = 0;
  for (const BreakEvent& e : r.events) dy = std::max(dy, std::fabs(e.y - P.crack_y));
  EXPECT_LT(dy, 6.0);
  ::testing::Test::RecordProperty("breaks", static_cast<int>(r.events.size()));
  ::testing::Test::RecordProperty("relaxations", r.relaxations);
  std::printf("%s: %zu breaks in %d relaxations, %d force evaluations\n", to_string(mode),
              r.events.size(), r.relaxations, r.force_evaluations);
}

TEST(Breaking, SingleModeStartsAtCrackTipsAndEndsBelowStrength) { run_mode(BreakMode::single); }
TEST(Breaking, BatchModeStartsAtCrackTipsAndEndsBelowStrength) { run_mode(BreakMode::batch); }

}  // namespace

namespace {

using namespace hf;

// The whole break_and_relax loop is deterministic: same events and bits on 1 and 2 threads
// (strengths drawn serially, ties broken by the lowest bond index).
TEST(Breaking, SameEventsAndBitsOnOneAndTwoThreads) {
  auto run = [](int threads, BreakMode mode) {
    set_thread_count(threads);
    Plate P = make_plate(1.5e-3);
    MechanicsParams mp;
    mp.tolerance = 1e-9;
    mp.break_mode = mode;
    mp.min_parallel = 0;
    mp.max_breaks_per_call = 25;
    Mechanics m(P.L.particles, P.L.bonds, mp);
    StrengthDisorder d;
    d.mean = 2e-3;
    d.delta = 0.6;
    d.seed = 11;
    m.assign_strengths(d);
    const BreakReport r = m.break_and_relax(0);
    set_thread_count(0);
    return std::pair{r, P.L.particles.x};
  };
  for (const BreakMode mode : {BreakMode::single, BreakMode::batch}) {
    const auto [r1, x1] = run(1, mode);
    const auto [r2, x2] = run(2, mode);
    ASSERT_EQ(r1.events.size(), r2.events.size());
    EXPECT_GT(r1.events.size(), 3u);
    for (std::size_t k = 0; k < r1.events.size(); ++k) {
      EXPECT_EQ(r1.events[k].bond, r2.events[k].bond);
      EXPECT_EQ(r1.events[k].ratio, r2.events[k].ratio);
    }
    EXPECT_EQ(x1, x2);
    EXPECT_EQ(r1.force_evaluations, r2.force_evaluations);
  }
}

}  // namespace
