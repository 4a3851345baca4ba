// Arrays streamed side by side start at different offsets modulo 4 KiB (array_stagger.hpp):
// the kernels' scratch carving, the core's staggered_vector and the stores that use it.
#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <vector>

#include "hydrofrac/core/pressure_grid.hpp"
#include "hydrofrac/core/staggered_vector.hpp"
#include "hydrofrac/kernels/adi_step.hpp"
#include "hydrofrac/kernels/relax.hpp"

namespace {

using namespace hf;

std::uintptr_t page_offset(const void* p) { return reinterpret_cast<std::uintptr_t>(p) % 4096; }

// The arrays [starts[k], starts[k] + n) lie inside [block, block + size), apart, and start at
// pairwise different offsets modulo 4 KiB.
void expect_staggered(const std::vector<const double*>& starts, std::ptrdiff_t n,
                      const double* block, std::ptrdiff_t size) {
  std::set<std::uintptr_t> offsets;
  for (std::size_t a = 0; a < starts.size(); ++a) {
    EXPECT_GE(starts[a], block);
    EXPECT_LE(starts[a] + n, block + size);
    for (std::size_t b = a + 1; b < starts.size(); ++b)
      EXPECT_TRUE(starts[a] + n <= starts[b] || starts[b] + n <= starts[a]) << a << " " << b;
    offsets.insert(page_offset(starts[a]));
  }
  EXPECT_EQ(offsets.size(), starts.size());
}

TEST(ArrayStagger, StrideHoldsTheArrayAndSteps576BytesModulo4KiB) {
  for (std::ptrdiff_t n : {1, 511, 512, 513, 2601, 1 << 20, (1 << 24) + 3}) {
    const std::ptrdiff_t s = staggered_stride(n);
    EXPECT_GE(s, n);
    EXPECT_LT(s, n + 512 + 72);
    EXPECT_EQ(s * 8 % 4096, 576) << n;
  }
}

TEST(ArrayStagger, AdiStepScratchArraysAreApartAndStaggered) {
  for (index_t n : {51, 512, 1024}) {  // 1024^2: every node array a multiple of 4 KiB
    std::vector<double> block(adi_step_scratch_size(n, n, 8));
    const auto s = adi_step_scratch(block.data(), n, n);
    const std::ptrdiff_t m = std::ptrdiff_t(n) * n;
    expect_staggered({s.t_x, s.t_y, s.rc, s.src, s.p_star}, m, block.data(),
                     static_cast<std::ptrdiff_t>(block.size()));
    EXPECT_LE(s.lines + adi_line_scratch_size(n, n, 8), block.data() + block.size());
    EXPECT_GE(s.lines, s.p_star + m);
  }
}

TEST(ArrayStagger, RelaxScratchArraysAreApartAndStaggered) {
  const index_t n = 4096, nb = 3 * n;
  std::vector<double> block(relax_scratch_size(n, nb));
  const auto s = relax_scratch(block.data(), n, nb);
  expect_staggered({s.zx, s.zy, s.dx, s.dy, s.spring_diag}, n, block.data(),
                   static_cast<std::ptrdiff_t>(block.size()));
  EXPECT_GE(s.bond_scale, s.spring_diag + n);
  EXPECT_LE(s.bond_scale + nb, block.data() + block.size());
}

TEST(StaggeredVector, LargeArraysTakeDistinctCacheLineAlignedOffsets) {
  std::vector<staggered_vector<double>> v;
  std::set<std::uintptr_t> offsets;
  for (int k = 0; k < 64; ++k) {  // 64 offsets in turn: 64 arrays in a row never share one
    v.emplace_back(1 << 12, double(k));
    EXPECT_EQ(page_offset(v.back().data()) % 64, 0u);
    offsets.insert(page_offset(v.back().data()));
  }
  EXPECT_EQ(offsets.size(), 64u);
  for (int k = 0; k < 64; ++k) {  // every element is usable (the sanitizers check the ends)
    v[k].back() = -1;
    EXPECT_EQ(v[k].front(), double(k));
  }
}

TEST(StaggeredVector, BehavesAsAVectorWhateverTheSize) {
  for (std::size_t n : {std::size_t(0), std::size_t(3), std::size_t(2047), std::size_t(2048),
                        std::size_t(100000)}) {
    staggered_vector<double> a(n, 1.5);
    a.push_back(2.5);
    staggered_vector<double> b = a;
    EXPECT_EQ(b.size(), n + 1);
    EXPECT_EQ(b.back(), 2.5);
    b.resize(2 * n + 5, 0.5);
    a = b;
    EXPECT_EQ(a, b);
    const std::vector<double> plain(a.begin(), a.end());
    EXPECT_TRUE(std::equal(plain.begin(), plain.end(), b.begin()));
  }
}

TEST(StaggeredVector, PressureGridFieldsStartAtDistinctOffsets) {
  PressureGrid g(1024, 1024, 1.0);  // 8 MiB per field: page-aligned under a plain allocator
  std::set<std::uintptr_t> offsets;
  for (const auto* f : {&g.P, &g.porosity, &g.permeability, &g.solid_fraction, &g.vsx, &g.vsy,
                        &g.number_density})
    offsets.insert(page_offset(f->data()));
  EXPECT_EQ(offsets.size(), 7u);
}

}  // namespace
