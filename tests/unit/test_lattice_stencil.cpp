// Unit tests of the stencil force kernel of the perfect lattice (lattice_stencil.hpp): the
// lattice is recognised (and anything else is not), its offsets name each particle's bonds in
// the CSR order, and the stencil pass gives the same bits
// as the two-pass CSR form (bond_forces + gather_bond_forces_max_dot) on random broken bonds,
// walls, body force, fext and fixed particles, odd and even nx and ny, both row shifts, on
// Serial and on Threads with 1 and 2 threads, in double and in float, with walls reaching into
// the bulk and few broken bonds; Mechanics' cg relaxation takes it, same bits. The sor sweep's
// four-lane form on the lattice (sor_stencil_simd4.hpp) gives sor_member_step's bits over
// whole sweeps, on the same cases and with particles in free flight, both sweep orders, and
// Mechanics' sor relaxation takes it, same bits. The fused CSR force gather and the sor sweep
// off the lattice, four particles at a time (csr_force_simd4.hpp), give the scalar
// particle-by-particle bits, on the lattice's bond list and on a thinned one.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "hydrofrac/core/bond_colouring.hpp"
#include "hydrofrac/core/float_lattice.hpp"
#include "hydrofrac/core/lattice_builder.hpp"
#include "hydrofrac/core/mechanics.hpp"
#include "hydrofrac/exec/exec.hpp"
#include "hydrofrac/kernels/lattice_forces.hpp"
#include "hydrofrac/kernels/lattice_stencil.hpp"
#include "hydrofrac/kernels/relax.hpp"

namespace {

using namespace hf;

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }
std::uint32_t bits(float v) { return std::bit_cast<std::uint32_t>(v); }

// build_lattice(nx, ny) perturbed: random positions, rest lengths, stiffnesses, broken bonds
// (1 in broken_one_in, some of them compressed so they repel), external forces, a few fixed
// particles, and one pair of E neighbours made coincident (length 0: scale 0), in the bulk
// where the lattice has one.
Lattice random_lattice(index_t nx, index_t ny, std::uint64_t seed, unsigned broken_one_in = 7) {
  LatticeSpec s;
  s.nx = nx;
  s.ny = ny;
  Lattice L = build_lattice(s);
  std::mt19937_64 g(seed);
  auto u = [&] { return static_cast<real>(g() >> 11) * 0x1.0p-53 - 0.5; };
  auto& p = L.particles;
  for (index_t q = 0; q < p.size(); ++q) {
    p.x[q] += 0.1 * u();
    p.y[q] += 0.1 * u();
    p.fext_x[q] = 1e-3 * u();
    p.fext_y[q] = 1e-3 * u();
    if (g() % 13 == 0) p.flags[q] |= particle_fixed;
  }
  for (index_t e = 0; e < L.bonds.size(); ++e) {
    L.bonds.k[e] = 1 + 0.5 * u();
    L.bonds.rest[e] = 1 + 0.1 * u();
    if (g() % broken_one_in == 0) L.bonds.broken[e] = 1;
  }
  const index_t q = (ny / 2) * nx + std::min(nx / 2, nx - 2);  // q + 1 in the same row
  p.x[q + 1] = p.x[q];
  p.y[q + 1] = p.y[q];
  return L;
}

// Walls cutting into the first and last columns and rows (depth 0.3 lattice spacings), or
// deeper.
template <class T = real>
WallsT<T> walls_for(const Lattice& L, real depth = 0.3) {
  const Extent e = lattice_extent(L.particles);
  WallsT<T> w;
  w.left = T(e.xmin + depth);
  w.right = T(e.xmax - depth);
  w.bottom = T(e.ymin + depth);
  w.top = T(e.ymax - depth);
  w.k = T(3.0);
  w.active = wall_left | wall_right | wall_bottom | wall_top;
  return w;
}

// A random direction d, components in [-0.5, 0.5).
template <class T>
void random_direction(std::uint64_t seed, std::vector<T>& dx, std::vector<T>& dy) {
  std::mt19937_64 r(seed);
  for (auto* v : {&dx, &dy})
    for (T& d : *v) d = static_cast<T>(static_cast<real>(r() >> 11) * 0x1.0p-53 - 0.5);
}

template <class T>
struct Forces {
  std::vector<T> fx, fy;
  MaxDot<T> md, md_no_d;
};

template <class T>
void expect_same_bits(const Forces<T>& a, const Forces<T>& b, const char* what) {
  ASSERT_EQ(a.fx.size(), b.fx.size());
  for (std::size_t q = 0; q < a.fx.size(); ++q) {
    ASSERT_EQ(bits(a.fx[q]), bits(b.fx[q])) << what << " fx, particle " << q;
    ASSERT_EQ(bits(a.fy[q]), bits(b.fy[q])) << what << " fy, particle " << q;
  }
  EXPECT_EQ(bits(a.md.max), bits(b.md.max)) << what;
  EXPECT_EQ(bits(a.md.dot), bits(b.md.dot)) << what;
  EXPECT_EQ(bits(a.md_no_d.max), bits(b.md_no_d.max)) << what;
  EXPECT_EQ(bits(a.md_no_d.dot), bits(b.md_no_d.dot)) << what;
}

// The two-pass CSR form (the reference) or the stencil pass (its vectors `lanes` wide), with
// and without a direction d.
template <int lanes = simd4::widest_lanes, class Space, class T>
Forces<T> forces(Space sp, ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc,
                 const WallsT<T>& w, const BodyForceT<T>& g, const std::vector<T>& dx,
                 const std::vector<T>& dy, bool stencil) {
  std::vector<T> scale(b.n);
  Forces<T> f;
  auto eval = [&](const T* ddx, const T* ddy) {
    if (stencil) return stencil_forces_max_dot<lanes>(sp, p, b, inc, w, g, ddx, ddy);
    bond_forces(sp, p, b, scale.data());
    return gather_bond_forces_max_dot(sp, p, b, inc, scale.data(), w, g, ddx, ddy);
  };
  f.md_no_d = eval(nullptr, nullptr);
  std::fill(p.fx, p.fx + p.n, T(0));
  f.md = eval(dx.data(), dy.data());
  f.fx.assign(p.fx, p.fx + p.n);
  f.fy.assign(p.fy, p.fy + p.n);
  return f;
}

void check_stencil_matches_csr(Lattice& L, std::uint64_t seed, real wall_depth = 0.3) {
  const IncidenceView inc = L.bonds.incidence();
  ASSERT_GT(inc.lattice.nx, 0);
  const Walls w = walls_for(L, wall_depth);
  const BodyForce g{1e-5, -2e-4};
  std::vector<real> dx(L.particles.size()), dy(L.particles.size());
  random_direction(seed, dx, dy);
  IncidenceView csr = inc;
  csr.lattice = {};
  const ParticleView p = L.particles.view();
  const BondView b = L.bonds.view();
  const Forces<real> ref = forces(Serial{}, p, b, csr, w, g, dx, dy, false);
  expect_same_bits(forces(Serial{}, p, b, inc, w, g, dx, dy, true), ref, "Serial");
  // the narrower vectors too, where the target has eight lanes (the scalar rows where none)
  if constexpr (simd4::widest_lanes == 8)
    expect_same_bits(forces<4>(Serial{}, p, b, inc, w, g, dx, dy, true), ref, "4 lanes");
  expect_same_bits(forces<1>(Serial{}, p, b, inc, w, g, dx, dy, true), ref, "scalar rows");
  for (int threads : {1, 2}) {
    set_thread_count(threads);
    expect_same_bits(forces(Threads{0}, p, b, inc, w, g, dx, dy, true), ref,
                     threads == 1 ? "Threads, 1 thread" : "Threads, 2 threads");
    expect_same_bits(forces(Threads{0}, p, b, csr, w, g, dx, dy, false), ref, "CSR on Threads");
    // relax's entry point takes the stencil exactly when the incidence describes a lattice
    RelaxScratch scratch{};
    std::vector<real> scale(L.bonds.size());
    scratch.bond_scale = scale.data();
    const MaxDot<real> m = net_forces_dot(Threads{0}, L.particles.view(), L.bonds.view(), inc, w,
                                          g, scratch, dx.data(), dy.data());
    EXPECT_EQ(bits(m.dot), bits(ref.md.dot));
  }
  set_thread_count(0);
}

TEST(LatticeStencil, BuildLatticeIsRecognised) {
  for (index_t nx : {2, 3, 7, 10}) {
    for (index_t ny : {2, 3, 8, 9}) {
      LatticeSpec s;
      s.nx = nx;
      s.ny = ny;
      const Lattice L = build_lattice(s);
      const LatticeStencil st = L.bonds.incidence().lattice;
      EXPECT_EQ(st.nx, nx);
      EXPECT_EQ(st.ny, ny);
      EXPECT_EQ(st.shift0, 0);
      EXPECT_EQ(row_first_bond(st, ny - 1) + nx - 1, L.bonds.size());
    }
  }
  const Lattice B = lattice_in_box(40, 40.0, 30.0, 1.0, 1.0);
  EXPECT_EQ(B.bonds.incidence().lattice.nx, 40);
}

// The lattice's own enumeration of each particle's bonds (for_each_bond on a LatticeStencil:
// fixed offsets, what the edge columns and the top and bottom rows take) names the same bonds
// and other ends, in the same order, as the CSR incidence, on every particle, both row shifts
// (build_lattice's rows from the second on: row 0 then has shift 1).
TEST(LatticeStencil, LatticeBondOrderIsTheCsrOrder) {
  for (index_t nx : {2, 3, 4, 7, 10}) {
    for (index_t ny : {2, 3, 4, 8, 9}) {
      for (index_t shift0 : {0, 1}) {
        LatticeSpec spec;
        spec.nx = nx;
        spec.ny = ny + shift0;
        const Lattice full = build_lattice(spec);
        BondStore b;  // rows shift0 .. of the built lattice
        for (index_t e = 0; e < full.bonds.size(); ++e)
          if (full.bonds.i[e] >= shift0 * nx)
            b.add(full.bonds.i[e] - shift0 * nx, full.bonds.j[e] - shift0 * nx, 1.0, 1.0, 1.0);
        b.build_incidence(nx * ny);
        const IncidenceView inc = b.incidence();
        ASSERT_EQ(inc.lattice.nx, nx);
        ASSERT_EQ(inc.lattice.ny, ny);
        ASSERT_EQ(inc.lattice.shift0, shift0);
        const BondView bv = b.view();
        for (index_t q = 0; q < nx * ny; ++q) {
          std::vector<std::pair<index_t, index_t>> csr, lattice;
          for_each_bond(bv, inc, q, [&](index_t e, index_t o) { csr.emplace_back(e, o); });
          for_each_bond(bv, inc.lattice, q,
                        [&](index_t e, index_t o) { lattice.emplace_back(e, o); });
          ASSERT_EQ(lattice, csr) << "nx " << nx << " ny " << ny << " shift0 " << shift0
                                  << " particle " << q;
        }
      }
    }
  }
}

TEST(LatticeStencil, OtherBondListsAreNotALattice) {
  LatticeSpec s;
  s.nx = 6;
  s.ny = 5;
  Lattice L = build_lattice(s);
  const index_t n = L.particles.size();
  BondStore& b = L.bonds;
  const LatticeStencil st = b.incidence().lattice;
  ASSERT_TRUE(stencil_matches(st, b.i.data(), b.j.data(), b.size(), n));
  EXPECT_FALSE(stencil_matches(st, b.i.data(), b.j.data(), b.size() - 1, n));
  EXPECT_FALSE(stencil_matches(st, b.i.data(), b.j.data(), b.size(), n + 1));
  std::swap(b.j[10], b.j[11]);  // two bonds of one particle reordered
  EXPECT_FALSE(stencil_matches(st, b.i.data(), b.j.data(), b.size(), n));
  b.build_incidence(n);
  EXPECT_EQ(b.incidence().lattice.nx, 0);
  // Mechanics refuses bonds edited after build_incidence
  std::swap(b.j[10], b.j[11]);
  b.build_incidence(n);
  ASSERT_GT(b.incidence().lattice.nx, 0);
  b.j[3] = b.j[3] + 1;
  EXPECT_THROW(Mechanics(L.particles, b, MechanicsParams{}), std::invalid_argument);
  // a lattice with one bond removed is not one
  BondStore c;
  for (index_t e = 1; e < L.bonds.size(); ++e) c.add(L.bonds.i[e], L.bonds.j[e], 1, 1, 1);
  c.build_incidence(n);
  EXPECT_EQ(c.incidence().lattice.nx, 0);
  EXPECT_EQ(find_lattice_stencil(c.i.data(), c.j.data(), 0, n).nx, 0);
}

TEST(LatticeStencil, SameBitsAsTheTwoPassCsrForm) {
  // odd and even nx and ny; no bulk (nx <= 4 or ny = 2), one bulk row or column; several
  // groups of stencil_rows rows, several column tiles (nx > 2 stencil_tile + 4), several
  // reduction blocks (2048 particles), in parallel on two threads
  const index_t sizes[][2] = {{2, 2},  {2, 5},   {3, 4},   {4, 6},   {7, 2},    {5, 3},
                              {5, 4},  {6, 5},   {9, 8},   {10, 7},  {31, 40},  {64, 65},
                              {97, 50}, {300, 19}, {8300, 5}};
  static_assert(2 * stencil_tile + 4 < 8300 && stencil_rows < 40);  // three tiles, one short
  std::uint64_t seed = 1;
  for (const auto& nxy : sizes) {
    SCOPED_TRACE(testing::Message() << "nx " << nxy[0] << ", ny " << nxy[1]);
    Lattice L = random_lattice(nxy[0], nxy[1], seed++);
    check_stencil_matches_csr(L, seed++);
  }
}

// The vector rows (stencil_row_simd4.hpp: double, where the target has AVX) skip the selects
// of broken bonds and of each wall for a vector of particles none of which has one: here walls
// three spacings deep into the bulk and bonds broken 1 in 300, so that blocks of four or eight
// with and without each occur, and row lengths giving every remainder of the blocks (of
// four and of eight lanes).
TEST(LatticeStencil, SameBitsWithWallsInTheBulkAndFewBrokenBonds) {
  for (index_t nx : {40, 41, 42, 43, 44, 45, 46, 47, 300}) {
    SCOPED_TRACE(testing::Message() << "nx " << nx);
    Lattice L = random_lattice(nx, 37, 500 + nx, 300);
    check_stencil_matches_csr(L, 600 + nx, 2.9);
  }
}

// The kernels at T = float (the product runs double; bench_lattice measures both): the
// stencil pass gives the float CSR form's bits too, on Serial and on one and two threads.
TEST(LatticeStencil, SameBitsInFloat) {
  Lattice L = random_lattice(300, 19, 77);
  const IncidenceView inc = L.bonds.incidence();
  ASSERT_GT(inc.lattice.nx, 0);
  IncidenceView csr = inc;
  csr.lattice = {};
  const WallsT<float> w = walls_for<float>(L);
  const BodyForceT<float> g{1e-5f, -2e-4f};
  FloatLattice fl(L);
  std::vector<float> dx(fl.x.size()), dy(fl.x.size());
  random_direction(78, dx, dy);
  const Forces<float> ref = forces(Serial{}, fl.p, fl.b, csr, w, g, dx, dy, false);
  EXPECT_GT(ref.md.max, 0.f);
  expect_same_bits(forces(Serial{}, fl.p, fl.b, inc, w, g, dx, dy, true), ref, "Serial");
  for (int threads : {1, 2}) {
    set_thread_count(threads);
    expect_same_bits(forces(Threads{0}, fl.p, fl.b, inc, w, g, dx, dy, true), ref,
                     threads == 1 ? "1 thread" : "2 threads");
  }
  set_thread_count(0);
}

// A lattice whose row 0 is an odd row of build_lattice (shift0 = 1): build_lattice(nx, ny + 1)
// without its bottom row, bonds kept in their order.
TEST(LatticeStencil, SameBitsWithRowZeroShifted) {
  for (index_t nx : {8, 33}) {
    const index_t ny = 70;
    Lattice full = random_lattice(nx, ny + 1, 100 + nx);
    Lattice L = random_lattice(nx, ny, 1);  // storage of the right size, overwritten
    auto& p = L.particles;
    for (index_t q = 0; q < p.size(); ++q) {
      const index_t f = q + nx;
      p.x[q] = full.particles.x[f];
      p.y[q] = full.particles.y[f];
      p.fext_x[q] = full.particles.fext_x[f];
      p.fext_y[q] = full.particles.fext_y[f];
      p.flags[q] = full.particles.flags[f];
    }
    BondStore b;
    const BondStore& fb = full.bonds;
    for (index_t e = 0; e < fb.size(); ++e) {
      if (fb.i[e] < nx) continue;
      const index_t k = b.add(fb.i[e] - nx, fb.j[e] - nx, fb.rest[e], fb.k[e], 1.0);
      b.broken[k] = fb.broken[e];
    }
    b.build_incidence(p.size());
    L.bonds = b;
    const LatticeStencil st = L.bonds.incidence().lattice;
    EXPECT_EQ(st.nx, nx);
    EXPECT_EQ(st.ny, ny);
    EXPECT_EQ(st.shift0, 1);
    check_stencil_matches_csr(L, nx);
  }
}

// Three sor sweeps (all colours) from L's positions with `inc` (a lattice: runs of four members
// in vectors where the target has AVX; or not), each sweep's largest move and the positions.
struct SorRun {
  std::vector<real> x, y, maxd;
};
template <int lanes = 0, class Space>
SorRun sor_sweeps(Space sp, const Lattice& L0, IncidenceView inc, const Colouring& c,
                  index_t block, const Walls& w, real cap) {
  Lattice L = L0;
  const ParticleView p = L.particles.view();
  const ColouringView cv{c.members.data(), c.first.data(), c.colours, block};
  SorRun r;
  for (int k = 0; k < 3; ++k)
    r.maxd.push_back(
        sor_sweep<lanes>(sp, p, L.bonds.view(), inc, w, BodyForce{1e-5, -2e-4}, cv, 1.1, cap));
  r.x.assign(p.x, p.x + p.n);
  r.y.assign(p.y, p.y + p.n);
  return r;
}

// The reference: the same three sweeps with sor_member_step member after member, colour
// after colour, written out here (no kernel's vector form).
SorRun scalar_sor_sweeps(const Lattice& L0, IncidenceView inc, const Colouring& c, const Walls& w,
                         real cap) {
  Lattice L = L0;
  const ParticleView p = L.particles.view();
  SorRun r;
  for (int k = 0; k < 3; ++k) {
    real maxd = 0;
    for (index_t m = 0; m < c.first[c.colours]; ++m)
      maxd = std::max(maxd, sor_member_step(p, L.bonds.view(), inc, w, BodyForce{1e-5, -2e-4},
                                            c.members[m], 1.1, cap));
    r.maxd.push_back(maxd);
  }
  r.x.assign(p.x, p.x + p.n);
  r.y.assign(p.y, p.y + p.n);
  return r;
}

// L's incidences without every fifth bond of the list (the bonds stay, unreferenced): a bond
// list that is not the lattice, with particles of two to six bonds side by side.
struct ThinnedIncidence {
  std::vector<index_t> first, bond;
  IncidenceView view() const {
    return {first.data(), bond.data(), static_cast<index_t>(first.size()) - 1, {}};
  }
};
ThinnedIncidence thinned(const Lattice& L) {
  const IncidenceView inc = L.bonds.incidence();
  ThinnedIncidence t;
  t.first.push_back(0);
  for (index_t q = 0; q < inc.n; ++q) {
    for (index_t k = inc.first[q]; k < inc.first[q + 1]; ++k)
      if (inc.bond[k] % 5 != 2) t.bond.push_back(inc.bond[k]);
    t.first.push_back(static_cast<index_t>(t.bond.size()));
  }
  return t;
}

// a gives ref's bits: positions and each sweep's largest move.
void expect_same_run(const SorRun& a, const SorRun& ref, const char* what) {
  for (std::size_t q = 0; q < a.x.size(); ++q) {
    ASSERT_EQ(bits(a.x[q]), bits(ref.x[q])) << what << " x, particle " << q;
    ASSERT_EQ(bits(a.y[q]), bits(ref.y[q])) << what << " y, particle " << q;
  }
  for (int k = 0; k < 3; ++k) EXPECT_EQ(bits(a.maxd[k]), bits(ref.maxd[k])) << what << " sweep " << k;
}

void check_sor_matches_csr(const Lattice& L, const Walls& w, real cap) {
  const IncidenceView inc = L.bonds.incidence();
  ASSERT_GT(inc.lattice.nx, 0);
  IncidenceView csr = inc;
  csr.lattice = {};
  const Colouring c = colour_bond_graph(L.bonds, L.particles.size());
  ASSERT_EQ(c.colours, 3);
  const SorRun ref = scalar_sor_sweeps(L, csr, c, w, cap);
  EXPECT_GT(ref.maxd[0], 0.0);
  auto expect_same = [&](const SorRun& a, const char* what) { expect_same_run(a, ref, what); };
  const index_t wavefront = std::max<index_t>(c.bandwidth, 3 * L.bonds.incidence().lattice.nx);
  expect_same(sor_sweeps(Serial{}, L, csr, c, 0, w, cap), "CSR, Serial");
  expect_same(sor_sweeps(Serial{}, L, inc, c, 0, w, cap), "Serial");  // simd4::sor_lanes
  // simd4::sor_front_lanes
  expect_same(sor_sweeps(Serial{}, L, inc, c, wavefront, w, cap), "Serial, wavefront");
  // the other widths: each order in the other's lanes where they differ (eight lanes where the
  // target has them; the names, not 8: a discarded branch outside a template is still
  // instantiated), and member by member
  if constexpr (simd4::sor_front_lanes != simd4::sor_lanes) {
    expect_same(sor_sweeps<simd4::sor_front_lanes>(Serial{}, L, inc, c, 0, w, cap),
                "Serial, front's lanes");
    expect_same(sor_sweeps<simd4::sor_lanes>(Serial{}, L, inc, c, wavefront, w, cap),
                "Serial, wavefront, colour-sweep lanes");
  }
  expect_same(sor_sweeps<1>(Serial{}, L, inc, c, 0, w, cap), "Serial, member by member");
  for (int threads : {1, 2}) {
    set_thread_count(threads);
    expect_same(sor_sweeps(Threads{0}, L, inc, c, 0, w, cap),
                threads == 1 ? "Threads, 1 thread" : "Threads, 2 threads");
    expect_same(sor_sweeps(Threads{0}, L, inc, c, wavefront, w, cap), "Threads, wavefront");
    expect_same(sor_sweeps(Threads{0}, L, csr, c, 0, w, cap), "CSR, Threads");
  }
  set_thread_count(0);
  // A bond list that is not the lattice (the full list's colouring still holds for it).
  const ThinnedIncidence t = thinned(L);
  const SorRun tref = scalar_sor_sweeps(L, t.view(), c, w, cap);
  expect_same_run(sor_sweeps(Serial{}, L, t.view(), c, 0, w, cap), tref, "thinned, Serial");
  set_thread_count(2);
  expect_same_run(sor_sweeps(Threads{0}, L, t.view(), c, 0, w, cap), tref, "thinned, 2 threads");
  set_thread_count(0);
}

// random_lattice with the six bonds of one bulk particle broken and their rest lengths halved,
// so that no spring acts on it: it moves in free flight (sor_member_step's other branch).
Lattice with_free_particle(Lattice L) {
  const index_t nx = L.bonds.incidence().lattice.nx, ny = L.particles.size() / nx;
  const index_t q = (ny / 3) * nx + nx / 3;
  const IncidenceView inc = L.bonds.incidence();
  for (index_t k = inc.first[q]; k < inc.first[q + 1]; ++k) {
    L.bonds.broken[inc.bond[k]] = 1;
    L.bonds.rest[inc.bond[k]] *= 0.5;
  }
  L.particles.flags[q] &= ~particle_fixed;
  return L;
}

// Walls just clear of the particles of the third column and row from each side (by a
// thousandth of the spacing, where the positions are perturbed by up to 0.05): their
// neighbours in that column or row touch the wall or have it within a step.
Walls grazing_walls(const Lattice& L) {
  const auto& p = L.particles;
  const index_t nx = L.bonds.incidence().lattice.nx, ny = p.size() / nx;
  const index_t l = (ny / 2) * nx + 3, r = (ny / 2) * nx + nx - 4, bt = 3 * nx + nx / 2,
                t = (ny - 4) * nx + nx / 2;
  Walls w;
  w.left = p.x[l] - p.radius[l] - 1e-3;
  w.right = p.x[r] + p.radius[r] + 1e-3;
  w.bottom = p.y[bt] - p.radius[bt] - 1e-3;
  w.top = p.y[t] + p.radius[t] + 1e-3;
  w.k = 3.0;
  w.active = wall_left | wall_right | wall_bottom | wall_top;
  return w;
}

// The sor sweep: odd and even sizes, rows too short for a run of four members, several
// reduction blocks of members (2048) and wavefront blocks; no walls, walls at the edges,
// three spacings into the bulk (contact takes sor_member_step) and grazing particles (a step
// into a wall takes it too); the cap binding (0.1 of the radius) and not (10 radii); bonds
// broken 1 in 7 and 1 in 300; a particle in free flight.
TEST(LatticeStencil, SorSweepSameBitsAsTheCsrForm) {
  const index_t sizes[][2] = {{5, 4}, {13, 9}, {14, 6}, {40, 37}, {41, 30}, {97, 50}, {300, 19}};
  std::uint64_t seed = 900;
  for (const auto& nxy : sizes)
    for (unsigned broken_one_in : {7u, 300u}) {
      SCOPED_TRACE(testing::Message() << "nx " << nxy[0] << ", ny " << nxy[1] << ", broken 1 in "
                                      << broken_one_in);
      const Lattice L = with_free_particle(random_lattice(nxy[0], nxy[1], seed++, broken_one_in));
      for (real cap : {0.1, 10.0}) {
        SCOPED_TRACE(testing::Message() << "cap " << cap);
        check_sor_matches_csr(L, Walls{}, cap);
        check_sor_matches_csr(L, walls_for(L, 0.3), cap);
        check_sor_matches_csr(L, walls_for(L, 2.9), cap);
        if (nxy[0] >= 8 && nxy[1] >= 8) check_sor_matches_csr(L, grazing_walls(L), cap);
      }
    }
}

// lattice_forces (four particles at a time where the target has AVX: csr_force_simd4.hpp)
// gives the bits of particle_force_at particle by particle, on the lattice's bond list and on
// a thinned one, with broken bonds (1 in 7 and 1 in 300, some repelling), a coincident pair,
// walls none, at the edges and three spacings deep, body force and fext, on Serial and on 1
// and 2 threads.
TEST(LatticeForces, FusedGatherSameBitsAsParticleByParticle) {
  const index_t sizes[][2] = {{5, 4}, {13, 9}, {40, 37}, {97, 50}};
  std::uint64_t seed = 1300;
  const BodyForce g{1e-5, -2e-4};
  for (const auto& nxy : sizes)
    for (unsigned broken_one_in : {7u, 300u}) {
      Lattice L = random_lattice(nxy[0], nxy[1], seed++, broken_one_in);
      const ThinnedIncidence t = thinned(L);
      const ParticleView p = L.particles.view();
      const BondView b = L.bonds.view();
      for (const IncidenceView inc : {L.bonds.incidence(), t.view()})
        for (const Walls& w : {Walls{}, walls_for(L, 0.3), walls_for(L, 2.9)}) {
          SCOPED_TRACE(testing::Message() << "nx " << nxy[0] << ", ny " << nxy[1] << ", broken 1 in "
                                          << broken_one_in << ", thinned " << (inc.bond != L.bonds.incidence().bond)
                                          << ", walls " << w.active << " at " << w.left);
          std::vector<real> rx(p.n), ry(p.n);
          for (index_t q = 0; q < p.n; ++q) {
            const ParticleForce<real> f = particle_force_at(p, b, inc, w, g, q, p.x[q], p.y[q]);
            rx[q] = f.fx;
            ry[q] = f.fy;
          }
          auto expect_same = [&](const char* what) {
            for (index_t q = 0; q < p.n; ++q) {
              ASSERT_EQ(bits(p.fx[q]), bits(rx[q])) << what << " fx, particle " << q;
              ASSERT_EQ(bits(p.fy[q]), bits(ry[q])) << what << " fy, particle " << q;
            }
          };
          lattice_forces(Serial{}, p, b, inc, w, g);
          expect_same("Serial");
          for (int threads : {1, 2}) {
            set_thread_count(threads);
            std::fill(p.fx, p.fx + p.n, 0.0);
            lattice_forces(Threads{0}, p, b, inc, w, g);
            expect_same(threads == 1 ? "1 thread" : "2 threads");
          }
          set_thread_count(0);
        }
    }
}

// A whole Mechanics relaxation of a random lattice by `scheme` on `threads` threads takes the
// stencil path (the stencil force for cg, the four-lane sweep for sor, where the target has
// AVX); forgetting the stencil (CSR path) gives the same bits.
void check_relaxation_unchanged(RelaxScheme scheme, index_t nx, std::uint64_t seed, int threads,
                                index_t max_iterations, index_t min_iterations) {
  Lattice a = random_lattice(nx, 48, seed);
  for (index_t q = 0; q < a.particles.size(); ++q) {
    a.particles.fext_x[q] *= 1e-3;
    a.particles.fext_y[q] *= 1e-3;
  }
  Lattice b = a;
  ASSERT_GT(a.bonds.incidence().lattice.nx, 0);
  b.bonds.lattice = {};
  MechanicsParams prm;
  prm.scheme = scheme;
  prm.tolerance = 1e-9;
  prm.max_iterations = max_iterations;
  prm.min_parallel = 0;
  prm.gravity = 9.81;
  prm.solid_density = 2.0;
  prm.particle_area = 1e-6;
  prm.walls[0] = {true, lattice_extent(a.particles).xmin + 0.2, 0, false, 0};
  set_thread_count(threads);
  Mechanics ma(a.particles, a.bonds, prm), mb(b.particles, b.bonds, prm);
  const RelaxReport ra = ma.relax(), rb = mb.relax();
  set_thread_count(0);
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_EQ(bits(ra.residual), bits(rb.residual));
  EXPECT_GT(ra.iterations, min_iterations);
  for (index_t q = 0; q < a.particles.size(); ++q) {
    ASSERT_EQ(bits(a.particles.x[q]), bits(b.particles.x[q])) << q;
    ASSERT_EQ(bits(a.particles.y[q]), bits(b.particles.y[q])) << q;
  }
  EXPECT_EQ(bits(ma.compute_forces()), bits(mb.compute_forces()));
}

TEST(LatticeStencil, MechanicsRelaxationIsUnchanged) {
  check_relaxation_unchanged(RelaxScheme::cg, 41, 7, 2, 300, 5);
}

// sor: the wavefront on one thread, colour after colour on two.
TEST(LatticeStencil, MechanicsSorRelaxationIsUnchanged) {
  for (int threads : {1, 2}) {
    SCOPED_TRACE(testing::Message() << threads << " threads");
    check_relaxation_unchanged(RelaxScheme::sor, 61, 8, threads, 200, 20);
  }
}

}  // namespace
