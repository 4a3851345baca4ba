// parallel_for (1D and 2D) and deterministic reductions (over items, over row groups) over
// execution spaces.
// This is the only place that lowers a loop per space. Functors are captured by value and
// must be trivially copyable (checked at compile time).
#pragma once
#include <algorithm>
#include <execution>
#include <functional>
#include <vector>

#include "hydrofrac/exec/counting_iterator.hpp"
#include "hydrofrac/exec/space.hpp"
#include "hydrofrac/exec/types.hpp"

namespace hf {

struct Extent2 {
  index_t nx = 0;  // fast index i in [0, nx)
  index_t ny = 0;  // slow index j in [0, ny): rows go to threads
};

// f(i) for i in [0, n).
template <class F>
void parallel_for(Serial, index_t n, F f) {
  static_assert(is_kernel_safe_v<F>, "kernel functors must be trivially copyable");
  for (index_t i = 0; i < n; ++i) f(i);
}

namespace detail {
// f(i) for i in [lo, hi): the one loop that calls a Threads kernel, whether it runs serially
// or chunk by chunk. Kept out of line so that f has a single call site, which GCC inlines
// (with the serial loop and the chunks' loop each calling f, it inlined f into one and
// called it out of line per item from the other: cg's preconditioner ran 4x slower on one
// thread than on two).
template <class F>
[[gnu::noinline]] void run_range(F f, index_t lo, index_t hi) {
  for (index_t i = lo; i < hi; ++i) f(i);
}
}  // namespace detail

template <class F>
void parallel_for(Threads s, index_t n, F f) {
  static_assert(is_kernel_safe_v<F>, "kernel functors must be trivially copyable");
  if (n <= 0) return;
  if (n < s.min_parallel || detail::single_thread().load(std::memory_order_relaxed)) {
    detail::run_range(f, 0, n);
    return;
  }
  // Contiguous chunks of up to 4096 items (at least 16 chunks), each a plain loop that
  // the compiler vectorises like the serial one: measured, a par_unseq loop over single
  // items streamed at a third of the plain loop's bandwidth (bench_foundation's triad).
  const index_t chunk = std::max<index_t>(1, std::min<index_t>(4096, n / 16));
  const index_t chunks = (n + chunk - 1) / chunk;
  std::for_each(std::execution::par, CountingIterator(0), CountingIterator(chunks),
                [=](index_t c) {
                  const index_t lo = c * chunk;
                  detail::run_range(f, lo, lo + chunk < n ? lo + chunk : n);
                });
}

// Start of part k of [0, n) split into `parts` contiguous parts as evenly as possible (part
// k is [part_begin(n, parts, k), part_begin(n, parts, k + 1))): how work items of a fixed
// count share a range, whatever runs them.
constexpr index_t part_begin(index_t n, index_t parts, index_t k) {
  return static_cast<index_t>(static_cast<long long>(n) * k / parts);
}

// f(j0, j1) for the groups of `rows` consecutive rows [j0, j1) of e (the last one may be
// shorter), groups in parallel: for kernels that carry data from row to row. The serial
// threshold of Threads counts all nx * ny items.
template <class Space, class F>
void parallel_for_rows(Space s, Extent2 e, index_t rows, F f) {
  static_assert(is_kernel_safe_v<F>, "kernel functors must be trivially copyable");
  const index_t ny = e.ny, groups = (e.ny + rows - 1) / rows;
  if constexpr (std::is_same_v<Space, Threads>)
    s.min_parallel = static_cast<long long>(e.nx) * e.ny >= s.min_parallel ? 0 : groups + 1;
  parallel_for(s, groups, [=](index_t gi) {
    const index_t j0 = gi * rows;
    f(j0, j0 + rows < ny ? j0 + rows : ny);
  });
}

// f(i, j) for i in [0, e.nx), j in [0, e.ny). Rows j run in parallel, i innermost.
// The serial threshold of Threads counts all nx * ny items.
template <class Space, class F>
void parallel_for(Space s, Extent2 e, F f) {
  static_assert(is_kernel_safe_v<F>, "kernel functors must be trivially copyable");
  const index_t nx = e.nx;
  parallel_for_rows(s, e, 1, [=](index_t j0, index_t j1) {
    for (index_t j = j0; j < j1; ++j)
      for (index_t i = 0; i < nx; ++i) f(i, j);
  });
}

// Block size of the deterministic reduction.
inline constexpr index_t reduce_block = 2048;

namespace detail {
// The reductions' common part: init joined, in order, with the `count` partial results that
// fill(out) writes into out[0 .. count), after the checks on the functors and values.
template <class F, class T, class Join, class Fill>
T join_in_order(index_t count, T init, Join join, Fill fill) {
  static_assert(is_kernel_safe_v<F>, "kernel functors must be trivially copyable");
  static_assert(is_kernel_safe_v<Join>, "join functors must be trivially copyable");
  static_assert(std::is_trivially_copyable_v<T>, "reduction values must be trivially copyable");
  std::vector<T> partial(static_cast<std::size_t>(count));
  fill(partial.data());
  T acc = init;
  for (index_t k = 0; k < count; ++k) acc = join(acc, partial[k]);
  return acc;
}
}  // namespace detail

// Deterministic reduction over the fixed blocks [b*B, (b+1)*B) of [0, n), B = reduce_block:
// returns init joined, in order, with fold(lo, hi) of each block, the block's own result,
// for kernels that take several items of a block at a time. The blocks depend only on n, so
// the bits are the same on every space and thread count.
template <class Space, class T, class Fold, class Join = std::plus<>>
T parallel_reduce_blocks(Space s, index_t n, Fold fold, T init, Join join = {}) {
  if (n <= 0) return init;  // join_in_order's checks still apply: it is instantiated below
  const index_t nblocks = (n + reduce_block - 1) / reduce_block;
  auto block_value = [=](index_t b) {
    const index_t lo = b * reduce_block;
    return fold(lo, std::min<index_t>(n, lo + reduce_block));
  };
  if (nblocks == 1) return join(init, block_value(0));
  // Each block is reduce_block items of work: go parallel over blocks when the whole
  // range is above the space's threshold.
  if constexpr (std::is_same_v<Space, Threads>)
    s.min_parallel = n >= s.min_parallel ? 0 : nblocks + 1;
  return detail::join_in_order<Fold>(nblocks, init, join, [&](T* out) {
    parallel_for(s, nblocks, [=](index_t b) { out[b] = block_value(b); });
  });
}

// Deterministic reduction: parallel_reduce_blocks with each block folded left from its first
// element, f(lo), joined in order with f(lo + 1), ... f(hi - 1).
template <class Space, class T, class F, class Join = std::plus<>>
T parallel_reduce(Space s, index_t n, F f, T init, Join join = {}) {
  static_assert(is_kernel_safe_v<F>, "kernel functors must be trivially copyable");
  return parallel_reduce_blocks(
      s, n,
      [=](index_t lo, index_t hi) {
        T acc = f(lo);
        for (index_t i = lo + 1; i < hi; ++i) acc = join(acc, f(i));
        return acc;
      },
      init, join);
}

// parallel_for_rows with a result per group: returns init joined, in group order, with
// f(j0, j1) of each group of `rows` consecutive rows of e. The groups depend only on e.ny and
// rows, so the bits are the same on every space and thread count.
template <class Space, class T, class F, class Join = std::plus<>>
T parallel_reduce_rows(Space s, Extent2 e, index_t rows, F f, T init, Join join = {}) {
  const index_t groups = e.ny > 0 ? (e.ny + rows - 1) / rows : 0;
  return detail::join_in_order<F>(groups, init, join, [&](T* out) {
    parallel_for_rows(s, e, rows, [=](index_t j0, index_t j1) { out[j0 / rows] = f(j0, j1); });
  });
}

// Common joins.
struct MaxJoin {
  template <class T>
  constexpr T operator()(T a, T b) const { return a < b ? b : a; }
};
struct MinJoin {
  template <class T>
  constexpr T operator()(T a, T b) const { return b < a ? b : a; }
};

}  // namespace hf
