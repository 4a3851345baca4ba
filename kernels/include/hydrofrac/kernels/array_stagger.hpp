// Where arrays that kernels read and write at the same index should start: at different
// offsets modulo 4 KiB. Two addresses 4 KiB apart fall in the same L1 set (64 sets of 64 B on
// this machine's Zen 3, as on most x86 cores), so k streams starting at the same offset
// share one set's 8 ways as they advance, and a load 4 KiB from a pending store waits for it
// (4K aliasing). Large allocations (glibc's mmap, any page allocator) all start at the same
// offset, and equal-sized arrays carved from one block at a multiple of 4 KiB do too.
// Measured (1024^2 grid, one thread, 11 arrays): the coefficient pass of an ADI step, which
// streams 15 rows at once, took 13 ns per node with every array at the same offset and 5 ns
// with the arrays 576 B apart; the whole step 54-58 ms against 22 ms (README, Benchmarks).
// The arithmetic is unchanged: results are the same bits.
#pragma once
#include <cstddef>

namespace hf {

// The period of the offsets and the step between successive arrays' starts [bytes]: nine
// cache lines, so 64 distinct offsets, each cache-line aligned. Core's staggered_vector
// hands them out in turn.
inline constexpr std::ptrdiff_t stagger_period = 4096;
inline constexpr std::ptrdiff_t stagger_step = 576;

// Elements (of any type) between the starts of successive arrays of n elements carved from
// one block: n rounded up to a multiple of 512 (stagger_period in doubles), plus 72
// (stagger_step in doubles), so that for doubles successive starts differ by 576 B modulo
// 4 KiB whatever n is and wherever the block starts.
constexpr std::ptrdiff_t staggered_stride(std::ptrdiff_t n) {
  constexpr std::ptrdiff_t period = stagger_period / 8, step = stagger_step / 8;
  return (n + period - 1) / period * period + step;
}

}  // namespace hf
