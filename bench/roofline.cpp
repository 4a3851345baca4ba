#include "roofline.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "hydrofrac/exec/exec.hpp"

namespace hfbench {

namespace {

// One triad pass: a[i] = b[i] + s * c[i] on the Threads space.
void triad(double* a, const double* b, const double* c, double s, hf::index_t n) {
  hf::Threads sp;
  hf::parallel_for(sp, n, [=](hf::index_t i) { a[i] = b[i] + s * c[i]; });
}

// Best rate [units/s] of run(reps), which does `reps` units of work: reps doubles from
// `reps` until one call takes over `min_seconds` (or passes `max_reps`), then the best of
// `samples` timed calls at that count.
template <class Run>
double best_rate(Run run, std::uint64_t reps, std::uint64_t max_reps, double min_seconds,
                 int samples) {
  using clock = std::chrono::steady_clock;
  auto seconds = [&] {
    const auto t0 = clock::now();
    run(reps);
    return std::chrono::duration<double>(clock::now() - t0).count();
  };
  while (seconds() <= min_seconds && reps <= max_reps) reps *= 2;
  double best = 0;
  for (int sample = 0; sample < samples; ++sample)
    best = std::max(best, static_cast<double>(reps) / seconds());
  return best;
}

double measure_triad(std::size_t n, int threads) {
  ThreadScope scope(threads);
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  const auto m = static_cast<hf::index_t>(n);
  triad(a.data(), b.data(), c.data(), 3.0, m);  // first touch and warm-up
  // Enough repetitions for ~50 ms per sample; best of 5 samples.
  const double passes_per_s = best_rate(
      [&](std::uint64_t reps) {
        for (std::uint64_t r = 0; r < reps; ++r) triad(a.data(), b.data(), c.data(), 3.0, m);
      },
      1, 1 << 20, 0.05, 5);
  benchmark::DoNotOptimize(a.data());
  return 24.0 * static_cast<double>(n) * passes_per_s;
}

// Adds of 1 in a dependent chain, `n` of them (a multiple of 16), 16 to a loop iteration so
// that the loop's own counter and branch stay out of the way: a tight loop of one add ran at
// two cycles an iteration on this machine's cores and read half the clock. Returns the sum
// so that nothing is dropped.
std::uint64_t add_chain(std::uint64_t n) {
  std::uint64_t x = 0;
  for (std::uint64_t i = 0; i < n; i += 16) {
#if defined(__x86_64__)
    asm volatile(".rept 16\n add $1, %0\n .endr" : "+r"(x));
#elif defined(__aarch64__)
    asm volatile(".rept 16\n add %0, %0, #1\n .endr" : "+r"(x));
#endif
  }
  return x;
}

// The same number of adds in four independent chains: as many per cycle as the core's
// integer units give this thread (four on Zen 3), fewer when another thread shares them.
std::uint64_t add_streams(std::uint64_t n) {
  std::uint64_t a = 0, b = 0, c = 0, d = 0;
  for (std::uint64_t i = 0; i < n; i += 16) {
#if defined(__x86_64__)
    asm volatile(".rept 4\n add $1, %0\n add $1, %1\n add $1, %2\n add $1, %3\n .endr"
                 : "+r"(a), "+r"(b), "+r"(c), "+r"(d));
#elif defined(__aarch64__)
    asm volatile(
        ".rept 4\n add %0, %0, #1\n add %1, %1, #1\n add %2, %2, #1\n add %3, %3, #1\n .endr"
        : "+r"(a), "+r"(b), "+r"(c), "+r"(d));
#endif
  }
  return a + b + c + d;
}

// Adds per second of `chain` (add_chain or add_streams): ~10 ms samples, best of three; 0 on
// targets without the inline assembly.
template <class Chain>
double add_rate(Chain chain) {
#if defined(__x86_64__) || defined(__aarch64__)
  return best_rate([&](std::uint64_t n) { benchmark::DoNotOptimize(chain(n)); },
                   std::uint64_t{1} << 16, std::uint64_t{1} << 40, 0.01, 3);
#else
  return 0;
#endif
}

}  // namespace

double core_clock_hz() { return add_rate(add_chain); }

double core_add_streams_hz() { return add_rate(add_streams); }

double two_core_clock_hz() {
  double other = 0;
  std::thread t([&] { other = core_clock_hz(); });
  const double mine = core_clock_hz();
  t.join();
  return std::min(mine, other);
}

double triad_bandwidth(std::size_t n, int threads) {
  static std::mutex m;
  static std::map<std::pair<std::size_t, int>, double> cache;
  std::lock_guard<std::mutex> lock(m);
  const auto key = std::make_pair(n, threads);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  const double bw = measure_triad(n, threads);
  cache.emplace(key, bw);
  return bw;
}

void report_bandwidth(benchmark::State& state, double items_per_iter, double bytes_per_item,
                      std::size_t probe_doubles, int threads) {
  const auto iters = static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<std::int64_t>(items_per_iter * iters));
  state.SetBytesProcessed(static_cast<std::int64_t>(items_per_iter * bytes_per_item * iters));
  const double probe = triad_bandwidth(probe_doubles, threads);
  state.counters["roofline_GBs"] = probe * 1e-9;
  state.counters["bw_fraction"] = benchmark::Counter(
      items_per_iter * bytes_per_item / probe, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["threads"] = threads;
  report_clock(state);
}

void report_clock(benchmark::State& state) {
  const double hz = core_clock_hz();
  if (hz <= 0) return;
  state.counters["core_GHz"] = hz * 1e-9;
  state.counters["core_adds_per_cycle"] = core_add_streams_hz() / hz;
  if (hf::thread_count() >= 2) state.counters["two_core_GHz"] = two_core_clock_hz() * 1e-9;
}

ThreadScope::ThreadScope(int n) { hf::set_thread_count(n); }
ThreadScope::~ThreadScope() { hf::set_thread_count(0); }

}  // namespace hfbench
