// Particle <-> grid coupling kernels on the paper's lattice (nx = 100, 51^2 grid), a
// 10^6-particle one (nx = 1000, 501^2 grid) and a 10^7 one (nx = 3162, 1582^2), on 1 and
// 2 threads.
// Minimal traffic per particle:
//   bin + deposit: read x, y, x_prev, y_prev, r_f (40 B) + by_row write and read (8 B) =
//                  48 B per particle (grid writes are ~1/4 per particle at ratio 2 and are
//                  counted as 7 fields * 8 B / 4 = 14 B): 62 B.
//   seepage:       read x, y (16 B), write fext_x, fext_y (16 B) = 32 B per particle
//                  (the gradient and density arrays are ~1/4 per particle: 24 B / 4 = 6 B).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "hydrofrac/core/grid_coupling.hpp"
#include "hydrofrac/core/lattice_builder.hpp"
#include "roofline.hpp"

namespace {

struct Setup {
  hf::Lattice L;
  hf::PressureGrid g;
  hf::GridCoupling cpl;
  explicit Setup(hf::index_t nx)
      : L(hf::lattice_in_box(nx, 1.0, 1.0)),
        g(hf::build_grid(1.0, 1.0, L.spec.spacing, 2.0)),
        cpl(L.particles.size(), g, hf::DepositParams<hf::real>{}) {
    for (hf::index_t o = 0; o < g.size(); ++o) g.P[o] = 1e5 * std::sin(0.01 * o);
  }
};

void BM_deposit(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(1));
  hfbench::ThreadScope scope(threads);
  Setup s(static_cast<hf::index_t>(state.range(0)));
  for (auto _ : state) {
    s.cpl.deposit(hf::Threads{}, s.L.particles, s.g, 1.0);
    benchmark::ClobberMemory();
  }
  const auto n = static_cast<std::size_t>(s.L.particles.size());
  hfbench::report_bandwidth(state, static_cast<double>(n), 62.0, n * 62 / 24, threads);
}
BENCHMARK(BM_deposit)->ArgNames({"nx", "threads"})->ArgsProduct({{100, 1000, 3162}, {1, 2}})
    ->UseRealTime()->Unit(benchmark::kMicrosecond);

// The binning alone (a stable counting sort by cell row), part of BM_deposit.
// Traffic per particle: read y twice (16 B), write by_row (4 B): 20 B.
void BM_bin_particles(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(1));
  hfbench::ThreadScope scope(threads);
  Setup s(static_cast<hf::index_t>(state.range(0)));
  const auto n = static_cast<hf::index_t>(s.L.particles.size());
  std::vector<hf::index_t> by_row(n), row_counts(hf::bin_row_counts_size(s.g.ny(), threads));
  const hf::CellBinsView bins{by_row.data(), row_counts.data(), n, s.g.ny() - 1, threads};
  for (auto _ : state) {
    hf::bin_particles(hf::Threads{}, s.L.particles.view(), s.g.view(), bins);
    benchmark::ClobberMemory();
  }
  hfbench::report_bandwidth(state, static_cast<double>(n), 20.0, std::size_t(n) * 20 / 24, threads);
}
BENCHMARK(BM_bin_particles)->ArgNames({"nx", "threads"})
    ->ArgsProduct({{100, 1000, 3162}, {1, 2}})->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_seepage(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(1));
  hfbench::ThreadScope scope(threads);
  Setup s(static_cast<hf::index_t>(state.range(0)));
  s.cpl.deposit(hf::Threads{}, s.L.particles, s.g, 1.0);
  for (auto _ : state) {
    s.cpl.seepage(hf::Threads{}, s.L.particles, s.g);
    benchmark::ClobberMemory();
  }
  const auto n = static_cast<std::size_t>(s.L.particles.size());
  hfbench::report_bandwidth(state, static_cast<double>(n), 38.0, n * 38 / 24, threads);
}
BENCHMARK(BM_seepage)->ArgNames({"nx", "threads"})->ArgsProduct({{100, 1000, 3162}, {1, 2}})
    ->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace
