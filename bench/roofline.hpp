// The roofline probe: this machine's streaming bandwidth (a STREAM triad a = b + s*c over
// the execution layer), measured in the same process as the kernels it judges; and the clock
// probe: the calling core's effective clock at the moment, so that a kernel held by its
// arithmetic rather than by memory can be read against how fast the core was running.
// Kernel benchmarks call report_bandwidth() to publish bytes/s, their fraction of the
// bandwidth and the clock.
#pragma once
#include <cstddef>

#include <benchmark/benchmark.h>

namespace hfbench {

// Best-of-several triad bandwidth [bytes/s] on `threads` threads with arrays of `n`
// doubles (3 arrays, 24 bytes per element moved, write-allocate not counted, as STREAM).
// Measured once per (n, threads) and cached for the process.
double triad_bandwidth(std::size_t n, int threads);

// The calling core's clock [Hz]: a chain of dependent integer adds (one cycle each on current
// x86-64 and AArch64 cores; 16 to a loop iteration, so that the loop's counter and branch do
// not count), best of three 10 ms samples. Measured afresh at every call. 0 on targets
// without the inline assembly.
double core_clock_hz();

// Integer adds per second in four independent chains, measured like core_clock_hz. Over the
// clock: the adds per cycle this thread gets (four on Zen 3), which drop when another thread
// shares the core's units, as on a VM whose virtual core is one hyperthread of a host core.
// The dependent chain does not see that sharing; a kernel held by its arithmetic does.
double core_add_streams_hz();

// core_clock_hz on two threads at once, the slower one's [Hz]: what the second core gives
// while the first is busy too. On a shared VM the second vCPU can fall behind for minutes
// (two-thread kernels then run as slowly as on one) while the first keeps its clock, which
// core_clock_hz alone does not see.
double two_core_clock_hz();

// Publishes core_clock_hz() as the counter core_GHz and core_add_streams_hz() over it as
// core_adds_per_cycle, and where the execution layer runs two or more threads
// two_core_clock_hz() as two_core_GHz (nothing where the clock is 0). Benchmarks with no
// bandwidth to report (time to solution, whole steps and runs) call it alone.
void report_clock(benchmark::State& state);

// Publishes, per iteration of `state`, the counters
//   bytes_per_second (via SetBytesProcessed), items_per_second (via SetItemsProcessed),
//   roofline_GBs  - the probe's bandwidth in the same configuration,
//   bw_fraction   - achieved bytes/s over the probe's,
//   core_GHz, core_adds_per_cycle, two_core_GHz - report_clock(), just after the timed loop.
// `bytes_per_item` is the minimal traffic the kernel must move per item (documented at
// each benchmark); the probe runs at a size of `probe_doubles` per array.
void report_bandwidth(benchmark::State& state, double items_per_iter, double bytes_per_item,
                      std::size_t probe_doubles, int threads);

// Sets the execution layer's thread count for the lifetime of the object.
struct ThreadScope {
  explicit ThreadScope(int n);
  ~ThreadScope();
};

}  // namespace hfbench
