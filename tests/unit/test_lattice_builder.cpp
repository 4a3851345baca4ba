// The triangular lattice and grid builders of SPEC.md section 2-3.
#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "hydrofrac/core/lattice_builder.hpp"
#include "hydrofrac/core/pressure_grid.hpp"

namespace {

using namespace hf;

TEST(LatticeBuilder, PaperLatticeHas11500Particles) {
  const Lattice L = lattice_in_box(100, 1.0, 1.0);
  EXPECT_EQ(L.spec.ny, 115);
  EXPECT_EQ(L.particles.size(), 11500);
  EXPECT_EQ(L.bonds.size(), 115 * 99 + 114 * 199);  // 34 071, as BENCH-R1.md
  EXPECT_DOUBLE_EQ(L.spec.spacing, 0.01);
  EXPECT_DOUBLE_EQ(L.particles.radius[0], 0.005);
}

TEST(LatticeBuilder, BenchR1SizesMatchTheirBondCounts) {
  for (auto [nx, bonds] : {std::pair{100, 34071}, {316, 344659}}) {
    LatticeSpec s;
    s.nx = nx;
    s.ny = static_cast<index_t>(std::lround(nx * 2 / std::sqrt(3.0)));
    const Lattice L = build_lattice(s);
    EXPECT_EQ(L.bonds.size(), bonds) << nx;
  }
}

// Every interior particle has 6 bonds (2 to 6 on the ring), each bond i < j of rest length a
// and as long as a in the built lattice.
void expect_six_neighbours_and_rest_lengths_a(const Lattice& L) {
  const auto& p = L.particles;
  const auto inc = L.bonds.incidence();
  const real a = L.spec.spacing;
  for (index_t q = 0; q < p.size(); ++q) {
    const index_t deg = inc.first[q + 1] - inc.first[q];
    if (!(p.flags[q] & particle_boundary)) EXPECT_EQ(deg, 6) << q;
    EXPECT_GE(deg, 2) << q;
    EXPECT_LE(deg, 6) << q;
  }
  for (index_t e = 0; e < L.bonds.size(); ++e) {
    const index_t i = L.bonds.i[e], j = L.bonds.j[e];
    EXPECT_LT(i, j);
    const real d = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]);
    EXPECT_NEAR(d, a, 1e-12 * a) << e;
    EXPECT_DOUBLE_EQ(L.bonds.rest[e], a);
  }
}

TEST(LatticeBuilder, InteriorParticlesHaveSixNeighboursAndAllRestLengthsAreA) {
  expect_six_neighbours_and_rest_lengths_a(lattice_in_box(40, 2.0, 1.7));
}

TEST(LatticeBuilder, IncidenceIsConsistentWithBonds) {
  Lattice L = lattice_in_box(13, 1.0, 1.0);
  const auto inc = L.bonds.incidence();
  const auto b = L.bonds.view();
  EXPECT_EQ(inc.first[inc.n], 2 * L.bonds.size());
  for (index_t q = 0; q < inc.n; ++q) {
    for (index_t c = inc.first[q]; c < inc.first[q + 1]; ++c) {
      const index_t e = inc.bond[c];
      if (c > inc.first[q]) EXPECT_LT(inc.bond[c - 1], e);  // fixed order: by bond index
      EXPECT_TRUE(b.i[e] == q || b.j[e] == q) << q << " " << e;
      EXPECT_EQ(other_end(b, e, q), b.i[e] == q ? b.j[e] : b.i[e]);
    }
  }
}

// The staggered direction (x for rows, y for columns) sticks out of the box by a/4 on each
// side; the other is centred.
TEST(LatticeBuilder, CentredInTheBox) {
  for (auto o : {LatticeOrientation::rows, LatticeOrientation::columns}) {
    const bool columns = o == LatticeOrientation::columns;
    const Lattice L = lattice_in_box(100, 1.0, 1.0, 1, 1e300, o);
    const Extent e = lattice_extent(L.particles);
    const real a = L.spec.spacing;
    EXPECT_NEAR(columns ? e.ymin : e.xmin, -0.25 * a, 1e-14);
    EXPECT_NEAR(columns ? e.ymax : e.xmax, 1.0 + 0.25 * a, 1e-14);
    const real lo = columns ? e.xmin : e.ymin, hi = columns ? e.xmax : e.ymax;
    EXPECT_NEAR(lo, 1.0 - hi, 1e-14);
    EXPECT_GT(lo, 0.0);
  }
}

// orientation = columns: the paper's lattice turned by 90 degrees, same spacing a = W / nx.
TEST(LatticeBuilder, ColumnsLatticeIs115ColumnsOf100) {
  const Lattice L = lattice_in_box(100, 1.0, 1.0, 1, 1e300, LatticeOrientation::columns);
  EXPECT_EQ(L.spec.nx, 115);
  EXPECT_EQ(L.spec.ny, 100);
  EXPECT_EQ(L.particles.size(), 11500);
  EXPECT_EQ(L.bonds.size(), 115 * 99 + 114 * 199);  // nx(ny-1) + (nx-1)(2ny-1)
  EXPECT_DOUBLE_EQ(L.spec.spacing, 0.01);
  const LatticeCounts n = lattice_counts(100, 1.0, 1.0, LatticeOrientation::columns);
  EXPECT_EQ(n.nx, 115);
  EXPECT_EQ(n.ny, 100);
}

TEST(LatticeBuilder, ColumnsInteriorHasSixNeighboursBondsAt90AndPlusMinus30) {
  const Lattice L = lattice_in_box(40, 2.0, 1.7, 1, 1e300, LatticeOrientation::columns);
  expect_six_neighbours_and_rest_lengths_a(L);
  const auto& p = L.particles;
  int vertical = 0, up = 0, down = 0;
  for (index_t e = 0; e < L.bonds.size(); ++e) {
    const index_t i = L.bonds.i[e], j = L.bonds.j[e];
    const real deg = std::atan2(p.y[j] - p.y[i], p.x[j] - p.x[i]) * 180 / 3.14159265358979323846;
    const real mod = std::fmod(deg + 360, 180);  // [0, 180)
    if (std::abs(mod - 90) < 1e-9) ++vertical;
    else if (std::abs(mod - 30) < 1e-9) ++up;
    else if (std::abs(mod - 150) < 1e-9) ++down;
    else ADD_FAILURE() << "bond " << e << " at " << deg << " deg";
  }
  const index_t nx = L.spec.nx, ny = L.spec.ny;
  EXPECT_EQ(vertical, nx * (ny - 1));
  EXPECT_EQ(up + down, (nx - 1) * (2 * ny - 1));
}

TEST(LatticeBuilder, ReferencePositionsAreTheBuiltOnes) {
  for (auto o : {LatticeOrientation::rows, LatticeOrientation::columns}) {
    const Lattice L = lattice_in_box(30, 3.0, 2.0, 1, 1e300, o);
    for (index_t q = 0; q < L.particles.size(); ++q) {
      const LatticePosition r = reference_position(L.spec, q);
      EXPECT_EQ(r.x, L.particles.x[q]) << q;
      EXPECT_EQ(r.y, L.particles.y[q]) << q;
    }
  }
}

TEST(LatticeBuilder, ColumnsLatticeHasStraightSidesAndStaggeredEnds) {
  const Lattice L = lattice_in_box(100, 1.0, 1.0, 1, 1e300, LatticeOrientation::columns);
  const Extent e = lattice_extent(L.particles);
  const real a = L.spec.spacing;
  // Every particle of the first and last column touches the lattice's x extent; the bottom
  // and top ends alternate by a/2 (the staggered edges).
  const index_t nx = L.spec.nx, ny = L.spec.ny;
  for (index_t j = 0; j < ny; ++j) {
    EXPECT_NEAR(L.particles.x[j * nx] - 0.5 * a, e.xmin, 1e-14);
    EXPECT_NEAR(L.particles.x[j * nx + nx - 1] + 0.5 * a, e.xmax, 1e-14);
  }
  for (index_t i = 0; i < nx; ++i)
    EXPECT_NEAR(L.particles.y[i] - 0.5 * a - e.ymin, (i & 1) ? 0.5 * a : 0.0, 1e-14);
}

TEST(LatticeBuilder, RefusesBadInput) {
  LatticeSpec s;
  s.ny = 10;
  s.stiffness = -1;
  EXPECT_THROW(build_lattice(s), std::invalid_argument);
  s.stiffness = 1;
  s.spacing = 0;
  EXPECT_THROW(build_lattice(s), std::invalid_argument);
  EXPECT_THROW(lattice_in_box(1, 1.0, 1.0), std::invalid_argument);
}

TEST(GridBuilder, PaperGridIs51By51AtTwiceTheSpacing) {
  const PressureGrid g = build_grid(1.0, 1.0, 0.01, 2.0);
  EXPECT_EQ(g.nx(), 51);
  EXPECT_EQ(g.ny(), 51);
  EXPECT_DOUBLE_EQ(g.spacing(), 0.02);
  EXPECT_EQ(g.P.size(), 51u * 51u);
  const PressureGrid g1 = build_grid(1.0, 1.0, 0.01, 1.0);
  EXPECT_EQ(g1.nx(), 101);
  const PressureGrid g4 = build_grid(1.0, 1.0, 0.01, 4.0);
  EXPECT_EQ(g4.nx(), 26);
}

TEST(GridBuilder, RefusesGridFinerThanLattice) {
  EXPECT_THROW(build_grid(1.0, 1.0, 0.01, 0.5), std::invalid_argument);
}

TEST(Views, AreTriviallyCopyable) {
  static_assert(std::is_trivially_copyable_v<ParticleView>);
  static_assert(std::is_trivially_copyable_v<BondView>);
  static_assert(std::is_trivially_copyable_v<IncidenceView>);
  static_assert(std::is_trivially_copyable_v<GridView>);
  SUCCEED();
}

}  // namespace
