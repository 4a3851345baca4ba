// Walls (eq. 3) as loading devices: the prescribed-stress (servo) wall of Appendix B
// delivers its stress to the interior, and prescribed wall velocities strain the lattice
// by the imposed amount (SPEC.md section 2).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hydrofrac/core/lattice_builder.hpp"
#include "hydrofrac/core/mechanics.hpp"

namespace {

using namespace hf;

// A lattice of nx x ny discs (k = 1e9 N/m) with stiff walls at its four extents, relaxed
// tightly (1e-11) and servoed to 1e-7.
struct WalledLattice {
  LatticeSpec s;
  Lattice L;
  Mechanics m;
  static LatticeSpec spec(index_t nx, index_t ny) {
    LatticeSpec s;
    s.nx = nx;
    s.ny = ny;
    s.stiffness = 1e9;
    return s;
  }
  static MechanicsParams params() {
    MechanicsParams mp;
    mp.tolerance = 1e-11;
    mp.wall_stiffness = 1e10;
    mp.servo_tolerance = 1e-7;
    return mp;
  }
  WalledLattice(index_t nx, index_t ny)
      : s(spec(nx, ny)), L(build_lattice(s)), m(L.particles, L.bonds, params()) {
    for (auto side : {WallSide::left, WallSide::right, WallSide::bottom, WallSide::top})
      m.place_wall_at_extent(side);
  }
};

TEST(ServoWall, DeliversThePrescribedStressToTheInterior) {
  WalledLattice box(40, 46);
  const LatticeSpec& s = box.s;
  Mechanics& m = box.m;
  const real s0 = -2e6;  // 2 MPa compressive (positive = extensional)
  WallSpec top = m.wall(WallSide::top);
  top.position += 0.3;  // start away from the lattice: the servo must find it
  top.servo = true;
  top.stress = s0;
  m.set_wall(WallSide::top, top);
  const RelaxReport r = m.relax();
  ASSERT_TRUE(r.converged) << r.residual << " servo iterations " << r.servo_iterations;
  EXPECT_GT(r.servo_iterations, 1);
  const real length = m.wall_length(WallSide::top);
  EXPECT_NEAR(m.wall_force(WallSide::top) / length, -s0, 1e-6 * -s0);
  // Every row of nx discs carries the wall force: its mean sigma_yy = F / (nx a), the
  // stress the servo was asked for (rescaled from the disc extent to nx a). Laterally
  // confined by stiff walls, the interior has sigma_xx = sigma_yy / 3.
  StressField st;
  m.compute_stress(st);
  const real expected = s0 * length / (s.nx * s.spacing);
  for (index_t j = 8; j < s.ny - 8; ++j) {
    real row = 0;
    for (index_t i = 0; i < s.nx; ++i) row += st.syy[j * s.nx + i];
    // the virial uses current bond vectors over the reference area A_i: O(strain) = 1.7e-3
    EXPECT_NEAR(row / s.nx / expected, 1.0, 3e-3) << "row " << j;
  }
  real syy = 0, sxx = 0;
  int n = 0;
  for (index_t j = 8; j < s.ny - 8; ++j)
    for (index_t i = 8; i < s.nx - 8; ++i) {
      syy += st.syy[j * s.nx + i];
      sxx += st.sxx[j * s.nx + i];
      ++n;
    }
  syy /= n, sxx /= n;
  EXPECT_NEAR(syy / expected, 1.0, 0.02);
  EXPECT_NEAR(sxx / syy, 1.0 / 3.0, 0.01);
}

TEST(ServoWall, AnOpposingPairCarriesTheStressAndTheNetLoadBetweenThem) {
  // Bottom and top both servo at the same remote stress, and a net upward load on the
  // lattice (as a lopsided fracture's seepage forces give): no position has each wall carry
  // exactly sigma L, since the pair must also carry the load. The pair's gap is servoed on
  // the mean of the two forces; the load shows as their difference, F_top - F_bottom = F.
  WalledLattice box(30, 36);
  Lattice& L = box.L;
  Mechanics& m = box.m;
  const real s0 = -2e6;
  for (auto side : {WallSide::bottom, WallSide::top}) {
    WallSpec w = m.wall(side);
    w.servo = true;
    w.stress = s0;
    m.set_wall(side, w);
  }
  const real F = 0.2 * -s0 * m.wall_length(WallSide::top);  // upward, 20 % of a wall's force
  const auto n = static_cast<real>(L.particles.size());
  for (index_t q = 0; q < L.particles.size(); ++q) L.particles.fext_y[q] = F / n;
  const RelaxReport r = m.relax();
  ASSERT_TRUE(r.converged) << r.residual << " servo iterations " << r.servo_iterations;
  const real ft = m.wall_force(WallSide::top), fb = m.wall_force(WallSide::bottom);
  const real length = m.wall_length(WallSide::top);  // the deformed lattice's extent
  EXPECT_NEAR(0.5 * (ft + fb) / length, -s0, 1e-6 * -s0);
  EXPECT_NEAR((ft - fb) / F, 1.0, 1e-6);
}

TEST(MovingWalls, UniaxialLoadingStrainsTheLatticeAsPrescribed) {
  // Uniaxial loading of a free-sided block by bottom/top walls moving together at a
  // strain rate, then relax.
  LatticeSpec s;
  s.nx = 30;
  s.ny = 36;
  Lattice L = build_lattice(s);
  const std::vector<real> Y = L.particles.y;
  MechanicsParams mp;
  mp.tolerance = 1e-10;  // round-off floor: k_w x 1e-16 x box size
  mp.max_iterations = 20000;
  mp.wall_stiffness = 1e3;
  Mechanics m(L.particles, L.bonds, mp);
  m.place_wall_at_extent(WallSide::bottom);
  m.place_wall_at_extent(WallSide::top);
  const real H = m.wall(WallSide::top).position - m.wall(WallSide::bottom).position;
  m.set_uniaxial(1e-5);  // per second
  for (int k = 0; k < 10; ++k) m.advance_walls(1.0);  // total strain 1e-4
  ASSERT_TRUE(m.relax().converged);
  // The walls close by 1e-4 H (H the disc extent); the disc radii at the two ends do not
  // compress, so the (ny - 1) bond layers take it all: strain 1e-4 H / ((ny - 1) a sqrt(3)/2)
  // in the uniform interior (wall overlap ~1e-7 H is negligible with k_w = 1000 k).
  const index_t j0 = 10, j1 = 25;
  const real d0 = Y[j1 * s.nx + 5] - Y[j0 * s.nx + 5];
  const real d1 = L.particles.y[j1 * s.nx + 5] - L.particles.y[j0 * s.nx + 5];
  const real expected = 1e-4 * H / ((s.ny - 1) * 0.8660254037844386);
  EXPECT_NEAR((d0 - d1) / d0 / expected, 1.0, 5e-3);
}

}  // namespace
