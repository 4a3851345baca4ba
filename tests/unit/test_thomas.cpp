// The batched Thomas solver against a LAPACK-style reference (Gaussian elimination with
// partial pivoting, as dgtsv) on random diagonally dominant systems: several lockstep
// widths W, line/element strides and counts, on every space; bit-identical on 1 and 2 threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "hydrofrac/exec/exec.hpp"
#include "hydrofrac/kernels/thomas.hpp"

namespace {

using namespace hf;

struct ThreadCountGuard {
  explicit ThreadCountGuard(int n) { set_thread_count(n); }
  ~ThreadCountGuard() { set_thread_count(0); }
};

// dgtsv-style solve of one line (dl, d, du, b contiguous), partial pivoting.
std::vector<double> gtsv(std::vector<double> dl, std::vector<double> d, std::vector<double> du,
                         std::vector<double> b) {
  const int n = static_cast<int>(d.size());
  std::vector<double> du2(n, 0.0);
  for (int i = 0; i < n - 1; ++i) {
    if (std::abs(d[i]) >= std::abs(dl[i])) {
      const double f = dl[i] / d[i];
      d[i + 1] -= f * du[i];
      b[i + 1] -= f * b[i];
      dl[i] = 0;
    } else {
      const double f = d[i] / dl[i];
      d[i] = dl[i];
      const double t = d[i + 1];
      d[i + 1] = du[i] - f * t;
      if (i < n - 2) { dl[i] = du[i + 1]; du[i + 1] = -f * dl[i]; }
      du[i] = t;
      std::swap(b[i], b[i + 1]);
      b[i + 1] -= f * b[i];
      du2[i] = i < n - 2 ? dl[i] : 0.0;
      if (i < n - 2) dl[i] = 0;  // reuse: du2 now holds the second superdiagonal
    }
  }
  b[n - 1] /= d[n - 1];
  if (n > 1) b[n - 2] = (b[n - 2] - du[n - 2] * b[n - 1]) / d[n - 2];
  for (int i = n - 3; i >= 0; --i) b[i] = (b[i] - du[i] * b[i + 1] - du2[i] * b[i + 2]) / d[i];
  return b;
}

struct Batch {
  index_t count, length;
  std::ptrdiff_t line_stride, elem_stride;
  std::vector<double> lo, di, up, rhs;
  std::ptrdiff_t at(index_t l, index_t k) const { return l * line_stride + k * elem_stride; }
};

// Lines either contiguous (elem_stride 1, line_stride >= length: rows of a padded grid) or
// interleaved (line_stride 1, elem_stride >= count: columns of a padded grid).
Batch random_batch(index_t count, index_t length, bool columns, index_t pad, unsigned seed) {
  Batch b{count, length, columns ? 1 : length + pad, columns ? count + pad : 1, {}, {}, {}, {}};
  const std::size_t size = static_cast<std::size_t>(b.at(count - 1, length - 1) + 1);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double nan = std::nan("");
  b.lo.assign(size, nan); b.di.assign(size, nan); b.up.assign(size, nan); b.rhs.assign(size, nan);
  for (index_t l = 0; l < count; ++l)
    for (index_t k = 0; k < length; ++k) {
      const auto q = b.at(l, k);
      b.lo[q] = k > 0 ? u(rng) : 0.0;
      b.up[q] = k + 1 < length ? u(rng) : 0.0;
      b.di[q] = (std::abs(b.lo[q]) + std::abs(b.up[q])) * (1.05 + std::abs(u(rng))) *
                (u(rng) < 0 ? -1.0 : 1.0);
      b.rhs[q] = 10 * u(rng);
    }
  return b;
}

std::vector<double> reference(const Batch& b) {
  std::vector<double> x = b.rhs;
  for (index_t l = 0; l < b.count; ++l) {
    std::vector<double> dl(b.length - 1), d(b.length), du(b.length - 1), r(b.length);
    for (index_t k = 0; k < b.length; ++k) {
      d[k] = b.di[b.at(l, k)];
      r[k] = b.rhs[b.at(l, k)];
      if (k > 0) dl[k - 1] = b.lo[b.at(l, k)];
      if (k + 1 < b.length) du[k] = b.up[b.at(l, k)];
    }
    const auto s = gtsv(dl, d, du, r);
    for (index_t k = 0; k < b.length; ++k) x[b.at(l, k)] = s[k];
  }
  return x;
}

template <int W, class Space>
std::vector<double> solve(Space sp, const Batch& b, index_t slots) {
  std::vector<double> x = b.rhs;
  TridiagLinesView<double> v{b.lo.data(), b.di.data(), b.up.data(), x.data(),
                             b.count, b.length, b.line_stride, b.elem_stride};
  std::vector<double> scratch(thomas_scratch_size<W>(v, slots), 0.0);
  solve_tridiag_lines<W>(sp, v, scratch.data(), slots);
  return x;
}

double max_rel_error(const Batch& b, const std::vector<double>& x, const std::vector<double>& ref) {
  double e = 0, s = 0;
  for (index_t l = 0; l < b.count; ++l)
    for (index_t k = 0; k < b.length; ++k) {
      const auto q = b.at(l, k);
      e = std::max(e, std::abs(x[q] - ref[q]));
      s = std::max(s, std::abs(ref[q]));
    }
  return e / s;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

template <int W>
void check_all(index_t count, index_t length, bool columns, index_t pad, unsigned seed) {
  SCOPED_TRACE(::testing::Message() << "W=" << W << " count=" << count << " length=" << length
                                    << (columns ? " columns" : " rows") << " pad=" << pad);
  const Batch b = random_batch(count, length, columns, pad, seed);
  const auto ref = reference(b);
  const auto xs = solve<W>(Serial{}, b, 5);
  EXPECT_LT(max_rel_error(b, xs, ref), 1e-12);
  // Padding entries are untouched (NaN stays NaN).
  for (std::size_t q = 0; q < xs.size(); ++q)
    if (std::isnan(b.rhs[q])) { ASSERT_TRUE(std::isnan(xs[q])); }
  Threads th;
  th.min_parallel = 0;
  std::vector<double> x1, x2;
  {
    ThreadCountGuard g(1);
    x1 = solve<W>(th, b, 7);
  }
  {
    ThreadCountGuard g(2);
    x2 = solve<W>(th, b, 7);
  }
  EXPECT_TRUE(same_bits(x1, x2)) << "1 and 2 threads differ";
  EXPECT_TRUE(same_bits(xs, x1)) << "Serial and Threads differ";
  EXPECT_TRUE(same_bits(xs, solve<W>(th, b, 1))) << "slot count changed the bits";
  // Nor does the lockstep width (four-lane vectors for W = 4, 8, 16, 32 on rows).
  EXPECT_TRUE(same_bits(xs, solve<1>(Serial{}, b, 5))) << "W and 1 differ";
}

TEST(ThomasLines, MatchesPivotingReferenceOnRows) {
  check_all<1>(37, 50, false, 0, 1);
  check_all<4>(37, 50, false, 3, 2);
  check_all<8>(64, 33, false, 0, 3);
  check_all<16>(21, 70, false, 5, 4);
}

TEST(ThomasLines, MatchesPivotingReferenceOnColumns) {
  check_all<1>(37, 50, true, 0, 5);
  check_all<4>(37, 50, true, 2, 6);
  check_all<8>(67, 41, true, 0, 7);
  check_all<16>(100, 29, true, 7, 8);
  check_all<32>(70, 64, true, 1, 9);
  // Batches of tridiag_twist_min_unknowns or more meet at their middle row: odd and even
  // lengths, lines of three rows, three lines.
  check_all<1>(64, 64, true, 0, 14);
  check_all<8>(61, 73, true, 3, 15);
  check_all<4>(2100, 3, true, 0, 16);
  check_all<1>(3, 2100, true, 1, 17);
}

TEST(ThomasLines, AdjacentLinesMeetAtTheirMiddleRowFromTheThresholdOn) {
  EXPECT_EQ(tridiag_twist_min_unknowns, 4096);  // the sizes of the tests here and of the ADI
  EXPECT_EQ(tridiag_meet_row(17, 23), 22);   // the plain order: from row 0 to the last
  EXPECT_EQ(tridiag_meet_row(60, 68), 67);   // 4080 nodes
  EXPECT_EQ(tridiag_meet_row(64, 64), 32);
  EXPECT_EQ(tridiag_meet_row(70, 65), 32);
  EXPECT_EQ(tridiag_meet_row(2100, 3), 1);
  EXPECT_EQ(tridiag_meet_row(3, 2100), 1050);
  EXPECT_EQ(tridiag_meet_row(4096, 2), 1);  // lines of two rows: nothing to meet between
}

TEST(ThomasLines, ShortAndSingleLines) {
  check_all<8>(1, 1, true, 0, 10);
  check_all<8>(3, 2, false, 0, 11);
  check_all<4>(5, 3, true, 1, 12);
}

// The two orders (adjacent lines row by row, separate lines in lockstep) do the same
// arithmetic per line: the same systems laid out as rows and as columns give the same bits
// (below tridiag_twist_min_unknowns: 1710 unknowns).
TEST(ThomasLines, RowsAndColumnsOrdersGiveTheSameBits) {
  const index_t count = 45, length = 38;
  const Batch r = random_batch(count, length, false, 0, 13);
  Batch c{count, length, 1, count, {}, {}, {}, {}};
  const std::size_t m = static_cast<std::size_t>(count) * length;
  c.lo.resize(m); c.di.resize(m); c.up.resize(m); c.rhs.resize(m);
  for (index_t l = 0; l < count; ++l)
    for (index_t k = 0; k < length; ++k) {
      c.lo[c.at(l, k)] = r.lo[r.at(l, k)];
      c.di[c.at(l, k)] = r.di[r.at(l, k)];
      c.up[c.at(l, k)] = r.up[r.at(l, k)];
      c.rhs[c.at(l, k)] = r.rhs[r.at(l, k)];
    }
  const auto xr = solve<4>(Serial{}, r, 3), xc = solve<4>(Serial{}, c, 3);
  std::size_t differ = 0;
  for (index_t l = 0; l < count; ++l)
    for (index_t k = 0; k < length; ++k)
      differ += std::memcmp(&xr[r.at(l, k)], &xc[c.at(l, k)], sizeof(double)) != 0;
  EXPECT_EQ(differ, 0u);
}

TEST(ThomasLines, RawKernelOnOneLineIsExactForKnownSolution) {
  // -x[k-1] + 2 x[k] - x[k+1] = 0 with x[0] = 1, x[n-1] = 0 rows: x linear.
  const index_t n = 11;
  std::vector<double> lo(n, -1.0), di(n, 2.0), up(n, -1.0), r(n, 0.0), s(2 * n);
  lo[0] = 0; up[0] = 0; di[0] = 1; r[0] = 1;
  lo[n - 1] = 0; up[n - 1] = 0; di[n - 1] = 1; r[n - 1] = 0;
  thomas_lines<1>(1, n, 0, 1, lo.data(), di.data(), up.data(), r.data(), s.data());
  for (index_t k = 0; k < n; ++k) EXPECT_NEAR(r[k], 1.0 - k / 10.0, 1e-14);
}

}  // namespace
