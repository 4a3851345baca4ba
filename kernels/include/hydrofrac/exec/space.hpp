// Execution spaces: where a parallel loop runs. Spaces are small value types chosen at
// compile time; the one place that lowers a loop per space is parallel.hpp.
//   Serial  - plain loops on the calling thread.
//   Threads - libstdc++ parallel algorithms (std::execution::par over contiguous chunks, each
//             a plain loop) on oneTBB, with a serial fallback below `min_parallel` work
//             items (a launch costs microseconds) and when limited to one thread.
#pragma once
#include <atomic>
#include <memory>
#include <mutex>

#include <tbb/global_control.h>
#include <tbb/info.h>

#include "hydrofrac/exec/types.hpp"

namespace hf {

struct Serial {
  static constexpr const char* name = "Serial";
};

struct Threads {
  static constexpr const char* name = "Threads";
  // Loops shorter than this run serially (measured: a par_unseq launch costs a few us on
  // two threads, more than ~4000 light iterations). Set 0 to force the parallel path.
  index_t min_parallel = 4096;
};

using DefaultSpace = Threads;

template <class S>
inline constexpr bool is_space_v = std::is_same_v<S, Serial> || std::is_same_v<S, Threads>;

namespace detail {
// True while the process is limited to one thread: Threads loops then take the plain
// serial loop (exactly the Serial space's code, no parallel launch at all).
inline std::atomic<bool>& single_thread() {
  static std::atomic<bool> flag{false};
  return flag;
}
}  // namespace detail

// Number of worker threads the Threads space may use, for the whole process.
// n <= 0 restores the machine's default (all cores); n = 1 runs every loop serially.
// Host-side only.
inline void set_thread_count(int n) {
  static std::mutex m;
  static std::unique_ptr<tbb::global_control> control;
  std::lock_guard<std::mutex> lock(m);
  control.reset();
  if (n > 0)
    control = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                    static_cast<std::size_t>(n));
  detail::single_thread().store(n == 1 || (n <= 0 && tbb::info::default_concurrency() == 1),
                                std::memory_order_relaxed);
}

// The number of threads the Threads space currently uses.
inline int thread_count() {
  return static_cast<int>(
      tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
}

// The machine's hardware concurrency as oneTBB sees it.
inline int hardware_threads() { return tbb::info::default_concurrency(); }

}  // namespace hf
