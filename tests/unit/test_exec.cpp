// The execution layer: the Threads space really runs on several threads, the counting
// iterator is random-access, and parallel_reduce and parallel_reduce_rows give the same bits
// on every space and thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include <tbb/task_arena.h>

#include "hydrofrac/exec/exec.hpp"

namespace {

using namespace hf;

struct ThreadCountGuard {
  explicit ThreadCountGuard(int n) { set_thread_count(n); }
  ~ThreadCountGuard() { set_thread_count(0); }
};

TEST(CountingIterator, IsRandomAccessAndCounts) {
  static_assert(std::is_same_v<std::iterator_traits<CountingIterator>::iterator_category,
                               std::random_access_iterator_tag>);
  CountingIterator a(3), b(10);
  EXPECT_EQ(b - a, 7);
  EXPECT_EQ(*(a + 4), 7);
  EXPECT_EQ(a[2], 5);
  EXPECT_TRUE(a < b);
}

TEST(Threads, ParallelForRunsOnTwoThreads) {
  if (hardware_threads() < 2) GTEST_SKIP() << "machine has a single hardware thread";
  ThreadCountGuard guard(2);
  ASSERT_EQ(thread_count(), 2);
  const index_t n = 1 << 16;
  std::vector<int> who(n, -1);
  std::vector<double> sink(n, 0.0);
  int* w = who.data();
  double* out = sink.data();
  Threads s;
  s.min_parallel = 0;
  // Enough work per item that oneTBB hands chunks to the second worker; repeated so a
  // briefly busy core cannot make the test flaky.
  std::set<int> seen;
  for (int attempt = 0; attempt < 20 && seen.size() < 2; ++attempt) {
    parallel_for(s, n, [=](index_t i) {
      double acc = i;
      for (int r = 0; r < 200; ++r) acc = std::sqrt(acc + r);
      out[i] = acc;
      w[i] = tbb::this_task_arena::current_thread_index();
    });
    seen.insert(who.begin(), who.end());
  }
  EXPECT_GE(seen.size(), 2u) << "the Threads space ran on one thread only: libstdc++ fell back "
                                "to serial (missing <tbb/tbb.h> or non-random-access iterator)";
  EXPECT_EQ(seen.count(-1), 0u) << "some indices were never visited";
}

TEST(Threads, SerialFallbackBelowThreshold) {
  ThreadCountGuard guard(2);
  const index_t n = 100;
  std::vector<int> who(n, -2);
  int* w = who.data();
  Threads s;  // default threshold is far above 100
  parallel_for(s, n, [=](index_t i) { w[i] = tbb::this_task_arena::current_thread_index(); });
  // Serial fallback runs on the calling thread, outside any TBB arena slot of a worker.
  EXPECT_EQ(std::set<int>(who.begin(), who.end()).size(), 1u);
}

TEST(ParallelFor2D, VisitsEveryCellOnce) {
  const Extent2 e{37, 53};
  std::vector<int> count(e.nx * e.ny, 0);
  int* c = count.data();
  const index_t nx = e.nx;
  Threads s;
  s.min_parallel = 0;
  parallel_for(s, e, [=](index_t i, index_t j) { c[j * nx + i] += 1; });
  for (int v : count) ASSERT_EQ(v, 1);
}

TEST(ParallelForRows, VisitsEveryRowOnceInGroups) {
  const Extent2 e{37, 53};
  std::vector<int> count(e.ny, 0), size(e.ny, 0);
  int* c = count.data();
  int* n = size.data();
  Threads s;
  s.min_parallel = 0;
  parallel_for_rows(s, e, 8, [=](index_t j0, index_t j1) {
    for (index_t j = j0; j < j1; ++j) c[j] += 1, n[j] = j1 - j0;
  });
  for (index_t j = 0; j < e.ny; ++j) {
    ASSERT_EQ(count[j], 1);
    ASSERT_EQ(size[j], j < 48 ? 8 : 5) << j;
  }
}

// parallel_reduce_rows joins the groups' results in group order: a sum of values whose
// order matters gives the serial loop's bits on one and two threads.
TEST(ParallelReduceRows, JoinsGroupsInOrder) {
  const Extent2 e{5, 203};
  std::vector<double> v(e.ny);
  for (index_t j = 0; j < e.ny; ++j) v[j] = std::ldexp(1.0 + 0.37 * j, (j * 17) % 61 - 30);
  const double* d = v.data();
  auto group_sum = [=](index_t j0, index_t j1) {
    double t = 0;
    for (index_t j = j0; j < j1; ++j) t += d[j];
    return t;
  };
  double serial = 0.5;
  for (index_t j0 = 0; j0 < e.ny; j0 += 16)
    serial += group_sum(j0, std::min<index_t>(j0 + 16, e.ny));
  Threads s;
  s.min_parallel = 0;
  for (int threads : {1, 2}) {
    ThreadCountGuard g(threads);
    const double r = parallel_reduce_rows(s, e, 16, group_sum, 0.5);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(r), std::bit_cast<std::uint64_t>(serial)) << threads;
  }
  EXPECT_EQ(parallel_reduce_rows(Serial{}, Extent2{5, 0}, 16, group_sum, 0.5), 0.5);
  EXPECT_EQ(parallel_reduce_rows(Serial{}, e, 16, [=](index_t j0, index_t) { return j0; }, 0,
                                 MaxJoin{}),
            192);
}

template <class Space>
double sum_with(Space s, const std::vector<double>& v) {
  const double* d = v.data();
  return parallel_reduce(s, static_cast<index_t>(v.size()), [=](index_t i) { return d[i]; }, 0.0);
}

TEST(ParallelReduce, SameBitsOnEverySpaceAndThreadCount) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> mag(-30.0, 30.0);
  for (index_t n : {1, 7, 2048, 2049, 100000, 1234567}) {
    std::vector<double> v(n);
    // Widely spread magnitudes make the sum sensitive to the order of additions.
    for (auto& x : v) x = std::ldexp(mag(rng) / 30.0, static_cast<int>(mag(rng)));
    const double serial = sum_with(Serial{}, v);
    Threads par;
    par.min_parallel = 0;
    double one, two;
    {
      ThreadCountGuard g(1);
      one = sum_with(par, v);
    }
    {
      ThreadCountGuard g(2);
      two = sum_with(par, v);
    }
    EXPECT_EQ(std::bit_cast<std::uint64_t>(serial), std::bit_cast<std::uint64_t>(one)) << n;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(serial), std::bit_cast<std::uint64_t>(two)) << n;
    // And it is a sum: compare with a long-double accumulation.
    long double ref = 0;
    for (double x : v) ref += x;
    EXPECT_NEAR(serial, static_cast<double>(ref), 1e-9 * (1 + std::abs(static_cast<double>(ref))));
  }
}

TEST(ParallelReduce, MaxJoinAndStructValues) {
  struct MinMax {
    double lo, hi;
  };
  std::vector<double> v(50000);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::sin(0.001 * i) * i;
  const double* d = v.data();
  Threads s;
  s.min_parallel = 0;
  const double mx = parallel_reduce(s, 50000, [=](index_t i) { return d[i]; }, -1e300, MaxJoin{});
  EXPECT_EQ(mx, *std::max_element(v.begin(), v.end()));
  const auto mm = parallel_reduce(
      s, 50000, [=](index_t i) { return MinMax{d[i], d[i]}; }, MinMax{1e300, -1e300},
      [](MinMax a, MinMax b) { return MinMax{std::min(a.lo, b.lo), std::max(a.hi, b.hi)}; });
  EXPECT_EQ(mm.lo, *std::min_element(v.begin(), v.end()));
  EXPECT_EQ(mm.hi, mx);
}

TEST(Views, AreTriviallyCopyable) {
  static_assert(is_kernel_safe_v<View1<double>>);
  static_assert(is_kernel_safe_v<View2<float>>);
  SUCCEED();
}

}  // namespace

// Code built against hydrofrac::exec does not fuse a * b + c into one rounding (its interface
// sets -ffp-contract=off). With contraction GCC fuses or not depending on how a kernel was
// inlined, so the same loop run by the plain one-thread loop and by TBB could differ in the
// last bit (it did, 20 December: PressureSolver.StepBitIdenticalOnOneAndTwoThreads).
static double multiply_add(double a, double b, double c) { return a * b + c; }

TEST(Exec, FloatingPointIsNotContracted) {
  volatile double a = 1.0 + std::ldexp(1.0, -30), b = 1.0 - std::ldexp(1.0, -30), c = -1.0;
  // a * b = 1 - 2^-60 rounds to 1, so the unfused result is exactly 0; std::fma gives -2^-60.
  EXPECT_EQ(std::fma(a, b, c), -std::ldexp(1.0, -60));
  EXPECT_EQ(multiply_add(a, b, c), 0.0);
  std::vector<double> x(64, double(a)), y(64, double(b)), z(64, double(c));
  for (std::size_t i = 0; i < x.size(); ++i) z[i] = x[i] * y[i] + z[i];  // vectorised
  for (double v : z) EXPECT_EQ(v, 0.0);
}
