// Pore-pressure solver benchmarks (issue 4): batched Thomas sweeps along x and y, the fused
// ADI half steps, and a full Peaceman-Rachford step, on n x n grids (n = 51 as in the
// paper's scenes, 1024, 4096),
// 1 and 2 threads; unknowns/s and the fraction of the roofline probe's bandwidth.
//
// Minimal bytes per unknown (8-byte doubles; scratch not counted: the x sweeps keep theirs
// in cache, the y sweeps stream one eliminated upper diagonal per unknown through it, which
// the minimal traffic of the problem does not include):
//   thomas_x / thomas_y (raw thomas_lines, generic arrays): read lower, diag, upper, rhs and
//       write the solution in place = 40 B.
//   adi_sweep_x / adi_sweep_y (fused half step, coefficients formed on the fly): read p_in,
//       t_along, t_across, rc, src (40 B) and the fixed code (1 B), write p_out (8 B) = 49 B
//       (the neighbouring line of p_in and t_across is reused from cache).
//   adi_step (coefficient pass + x sweep + y sweep, with solid velocity): the coefficient
//       pass reads P, K, phi, vsx, vsy (40 B) and writes t_x, t_y, rc, src (32 B) = 72 B;
//       with the two sweeps 72 + 2 * 49 = 170 B. (A fully fused step could not move less than
//       reading P, K, phi, vsx, vsy and writing P, 48 B: the later performance issue's floor.)
// The probe runs at the footprint of the arrays each benchmark streams.
// The benchmarks' own arrays are staggered_vector, laid out as the product's node arrays
// (array_stagger.hpp); 4 KiB-aligned ones made Thomas x and y at 4096^2 1.4-1.7x slower.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "hydrofrac/core/pressure_grid.hpp"
#include "hydrofrac/core/pressure_solver.hpp"
#include "hydrofrac/core/staggered_vector.hpp"
#include "hydrofrac/exec/exec.hpp"
#include "hydrofrac/kernels/pressure_adi.hpp"
#include "hydrofrac/kernels/thomas.hpp"
#include "roofline.hpp"

namespace {

using namespace hf;

// Lines with no-flow ends and unit row sums (I + a L): repeated solves stay O(1).
struct LineSystem {
  staggered_vector<double> lo, di, up, rhs;  // as the product lays out its grid arrays
  explicit LineSystem(index_t n, bool along_x) {
    const std::size_t m = static_cast<std::size_t>(n) * n;
    lo.resize(m); di.resize(m); up.resize(m); rhs.resize(m);
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(0.5, 2.0);
    for (index_t j = 0; j < n; ++j)
      for (index_t i = 0; i < n; ++i) {
        const std::size_t q = static_cast<std::size_t>(j) * n + i;
        const index_t k = along_x ? i : j;  // position along the line
        lo[q] = k > 0 ? -u(rng) : 0.0;
        up[q] = k + 1 < n ? -u(rng) : 0.0;
        di[q] = 1.0 - lo[q] - up[q];
        rhs[q] = u(rng);
      }
  }
};

template <int W>
void BM_thomas(benchmark::State& state, bool along_x) {
  const auto n = static_cast<index_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  hfbench::ThreadScope scope(threads);
  LineSystem s(n, along_x);
  const index_t slots = 64;
  TridiagLinesView<double> v{s.lo.data(), s.di.data(), s.up.data(), s.rhs.data(), n, n,
                             along_x ? n : 1, along_x ? 1 : n};
  std::vector<double> scratch(thomas_scratch_size<W>(v, slots));
  for (auto _ : state) {
    solve_tridiag_lines<W>(Threads{}, v, scratch.data(), slots);
    benchmark::ClobberMemory();
  }
  const double unknowns = static_cast<double>(n) * n;
  hfbench::report_bandwidth(state, unknowns, 40.0, static_cast<std::size_t>(unknowns) * 5 / 3,
                            threads);
}

template <int W>
void BM_thomas_x(benchmark::State& state) { BM_thomas<W>(state, true); }
template <int W>
void BM_thomas_y(benchmark::State& state) { BM_thomas<W>(state, false); }

PressureGrid bench_grid(index_t n) {
  PressureGrid g(n, n, 1.0);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (index_t q = 0; q < g.size(); ++q) {
    g.porosity[q] = 0.2 + 0.1 * u(rng);
    g.permeability[q] = 1e-15 * (0.5 + u(rng));
    g.P[q] = 1e6 * u(rng);
  }
  return g;
}

PressureSolver bench_solver() {
  BoundaryConditions bc;
  bc.south = SideBC::dirichlet(1e6);
  bc.north = SideBC::dirichlet(0);
  PressureSolverOptions opt;
  opt.scheme = AdiScheme::peaceman_rachford;
  opt.validate_fields = false;
  return PressureSolver(FluidParams{}, bc, {}, opt);
}

// dt giving alpha = D dt / dx^2 ~ 10 (SPEC.md: 1-25 in the paper's scenes).
constexpr double bench_dt = 10.0 * 1.0 * 1e-3 * 0.25 * 4.5e-10 / 1e-15;

template <int W>
void BM_adi_sweep(benchmark::State& state, bool along_x) {
  const auto n = static_cast<index_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  hfbench::ThreadScope scope(threads);
  PressureGrid g = bench_grid(n);
  PressureSolver solver = bench_solver();
  const PressureCoeffView c = solver.prepare(g.view(), 0.0);
  std::vector<double> out(g.P.size());
  const index_t slots = 64;
  std::vector<double> scratch(adi_scratch_size<W>(n, n, along_x ? n : 1, slots));
  AdiSweepT<double> s = along_x ? adi_sweep_x(c, static_cast<const double*>(g.P.data()), out.data())
                                : adi_sweep_y(c, static_cast<const double*>(g.P.data()), out.data());
  const FixedValues<double> vals = solver.fixed_values(0.0);
  for (index_t q = 0; q < g.size(); ++q)
    if (c.fixed[q]) out[q] = vals.v[c.fixed[q]];
  s.h = 0.5 * bench_dt; s.theta = 1; s.hs = s.h;
  for (auto _ : state) {
    adi_half_step<W>(Threads{}, s, scratch.data(), slots);
    benchmark::ClobberMemory();
  }
  const double unknowns = static_cast<double>(n) * n;
  hfbench::report_bandwidth(state, unknowns, 49.0, static_cast<std::size_t>(unknowns) * 2,
                            threads);
}

template <int W>
void BM_adi_sweep_x(benchmark::State& state) { BM_adi_sweep<W>(state, true); }
template <int W>
void BM_adi_sweep_y(benchmark::State& state) { BM_adi_sweep<W>(state, false); }

void BM_adi_step(benchmark::State& state) {
  const auto n = static_cast<index_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  hfbench::ThreadScope scope(threads);
  PressureGrid g = bench_grid(n);
  PressureSolver solver = bench_solver();
  solver.step(g.view(), bench_dt, 0.0);  // allocate the solver's arrays outside the timing
  double t = bench_dt;
  for (auto _ : state) {
    solver.step(g.view(), bench_dt, t);
    t += bench_dt;
    benchmark::ClobberMemory();
  }
  const double unknowns = static_cast<double>(n) * n;
  hfbench::report_bandwidth(state, unknowns, 170.0, static_cast<std::size_t>(unknowns) * 3,
                            threads);
  // The step's time over three streaming passes over its arrays at the probe's bandwidth:
  // P, K, phi, vsx, vsy, t_x, t_y, rc, src, p* (10 doubles) and the fixed code (1 byte)
  // per node. <= 2 is the performance issue's target at 1024^2.
  const double pass_bytes = 81.0 * unknowns;
  const double probe = hfbench::triad_bandwidth(static_cast<std::size_t>(unknowns) * 3, threads);
  // value x iterations / time, inverted: (time per step) / (3 passes' bytes / probe).
  state.counters["vs_3_passes"] = benchmark::Counter(
      3.0 * pass_bytes / probe, benchmark::Counter::kIsIterationInvariantRate |
                                    benchmark::Counter::kInvert);
}

void sizes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"n", "threads"})
      ->ArgsProduct({{51, 1024, 4096}, {1, 2}})
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_thomas_x<1>)->Apply(sizes);
BENCHMARK(BM_thomas_x<4>)->Apply(sizes);
// Adjacent lines (y) are eliminated all of a work item's at once, row by row: W is unused.
BENCHMARK(BM_thomas_y<1>)->Apply(sizes);
BENCHMARK(BM_adi_sweep_x<1>)->Apply(sizes);
BENCHMARK(BM_adi_sweep_x<4>)->Apply(sizes);
BENCHMARK(BM_adi_sweep_x<8>)->Apply(sizes);
BENCHMARK(BM_adi_sweep_x<16>)->Apply(sizes);
BENCHMARK(BM_adi_sweep_y<1>)->Apply(sizes);
BENCHMARK(BM_adi_step)->Apply(sizes);

}  // namespace
