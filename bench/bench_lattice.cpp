// Lattice mechanics kernels and relaxation schemes (SPEC.md section 9), on the paper's
// lattice (nx = 100, 11 500 particles), a 1.16e6-particle one (nx = 1000) and a 1.16e7 one
// (nx = 3162), 1 and 2 threads, each reported against the roofline probe; and BENCH-R1 time
// to solution per scheme.
//
// Minimal memory traffic per item (neighbour positions assumed to hit cache; each bond's
// data counted once per bond = 3 bonds per particle in the bulk; 6 incidences per particle;
// the other end of an incidence comes from the bond's ends i, j):
//   lattice_forces (fused gather), per particle: x, y, fext_x, fext_y, radius read (40 B),
//     fx, fy written (16 B), inc.first (4 B), 6 incidences x bond 4 = 24 B,
//     3 bonds x (i 4 + j 4 + rest 8 + k 8 + broken 1) = 75 B                     -> 159 B.
//   bond_forces + gather_bond_forces (two passes), per particle:
//     pass 1, 3 bonds x (i 4 + j 4 + rest 8 + k 8 + broken 1 + scale written 8) = 99 B;
//     pass 2, first 4 + 6 x bond 4 + 3 bonds x (i 4 + j 4 + scale 8) + x, y, radius, fext 40
//     + fx, fy written 16 = 132 B                                                -> 231 B.
//   stencil_forces_max_dot (perfect lattice, one pass, max |F| reduced), per particle:
//     x, y, fext_x, fext_y, radius read (40 B), fx, fy written (16 B), flags 1 B,
//     3 bonds x (rest 8 + k 8 + broken 1) = 51 B (no indices: neighbours and bonds are fixed
//     offsets)                                                                   -> 108 B;
//     with a direction d (F . d, as cg runs it) + dx, dy 16 B                    -> 124 B.
//   the same at T = float (BM_stencil_forces_float): 56 B.
//   sor sweep (all colours) on the perfect lattice, per particle: x, y, fext_x, fext_y,
//     radius read (40 B), flags 1 B, 3 bonds x (rest 8 + k 8 + broken 1) = 51 B, x, y
//     written 16 B (no indices, as the stencil force; no force written)         -> 108 B;
//     on any bond list (BM_sor_sweep_csr, the lattice's stencil forgotten): lattice_forces'
//     159 B + flags 1 + x, y written 16 - fx, fy written 16 (none)             -> 160 B;
//     sor colour sweep: the lattice's 108 B per member of the colour (its neighbours'
//     positions are the other colours' and assumed to hit cache).
//     (Until 24 December all three were counted at 176 B, the CSR form's with the force
//     written: the lattice's fractions 1.63 times, the CSR one's 1.1 times too high.)
//   cg iteration, per particle: 2 line moves (2 x 48 B: x, y, dx, dy read, x, y written) +
//     2 two-pass force evaluations with max |F| and F . d (2 x (231 + dx, dy 16 + flags 1)) +
//     preconditioner (fx, fy, old z, flags, x, y, radius 57 B + the springs' diagonal 8 B,
//     spring_diagonal's once per relaxation + new z written 16 = 81 B) + direction update
//     (z 16 + d read and written 32 + fx, fy 16 + flags 1 = 65 B)             -> 738 B.
//   cg iteration on the stencil path: the two force evaluations at 124 B each    -> 490 B.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "hydrofrac/core/bench_r1.hpp"
#include "hydrofrac/core/float_lattice.hpp"
#include "hydrofrac/core/mechanics.hpp"
#include "hydrofrac/exec/exec.hpp"
#include "hydrofrac/kernels/lattice_forces.hpp"
#include "hydrofrac/kernels/lattice_stencil.hpp"
#include "hydrofrac/kernels/relax.hpp"
#include "hydrofrac/kernels/relax_kernels.hpp"
#include "roofline.hpp"

namespace {

using namespace hf;

// BENCH-R1 lattice, slightly perturbed so the work is not at a trivial fixed point. One
// lattice is cached (the large one takes seconds to build and ~4 GB); kernels that move
// particles leave it perturbed, which changes nothing about their cost.
BenchR1& perturbed(index_t nx) {
  static std::unique_ptr<BenchR1> cached;
  if (!cached || cached->nx != nx) {
    cached.reset();
    cached = std::make_unique<BenchR1>(make_bench_r1(nx));
    auto& p = cached->lattice.particles;
    for (index_t q = 0; q < p.size(); ++q)
      if (!(p.flags[q] & particle_fixed)) p.x[q] += 1e-3 * std::sin(0.37 * q);
  }
  return *cached;
}

// Small (the paper's 11 500 particles), medium (1.16e6) and large (1.16e7) lattices.
void lattice_sizes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"nx", "threads"})
      ->ArgsProduct({{100, 1000, 3162}, {1, 2}})
      ->UseRealTime()
      ->Unit(benchmark::kMicrosecond);
}

constexpr std::size_t probe_size(index_t particles) {
  return static_cast<std::size_t>(particles) * 6;  // same footprint order as the lattice arrays
}

// The cached lattice at state.range(0) and its views, on state.range(1) threads.
struct LatticeBench {
  int threads;
  hfbench::ThreadScope scope;
  BenchR1& r;
  ParticleView p;
  BondView b;
  IncidenceView inc;
  explicit LatticeBench(const benchmark::State& state)
      : threads(static_cast<int>(state.range(1))),
        scope(threads),
        r(perturbed(static_cast<index_t>(state.range(0)))),
        p(r.lattice.particles.view()),
        b(r.lattice.bonds.view()),
        inc(r.lattice.bonds.incidence()) {}
};

void BM_lattice_forces(benchmark::State& state) {
  const LatticeBench l(state);
  const auto& [threads, scope, r, p, b, inc] = l;
  for (auto _ : state) {
    lattice_forces(Threads{}, p, b, inc, Walls{}, BodyForce{});
    benchmark::ClobberMemory();
  }
  hfbench::report_bandwidth(state, p.n, 159.0, probe_size(p.n), threads);
}
BENCHMARK(BM_lattice_forces)->Apply(lattice_sizes);

void BM_bond_forces_two_pass(benchmark::State& state) {
  const LatticeBench l(state);
  const auto& [threads, scope, r, p, b, inc] = l;
  std::vector<real> scale(b.n);
  for (auto _ : state) {
    bond_forces(Threads{}, p, b, scale.data());
    gather_bond_forces(Threads{}, p, b, inc, scale.data(), Walls{}, BodyForce{});
    benchmark::ClobberMemory();
  }
  hfbench::report_bandwidth(state, p.n, 231.0, probe_size(p.n), threads);
}
BENCHMARK(BM_bond_forces_two_pass)->Apply(lattice_sizes);

// The same net force in stencil form (perfect lattice: one pass, no bond scratch, same bits),
// with max |F| over free particles reduced.
void BM_stencil_forces(benchmark::State& state) {
  const LatticeBench l(state);
  const auto& [threads, scope, r, p, b, inc] = l;
  if (inc.lattice.nx == 0) state.SkipWithError("not a perfect lattice");
  for (auto _ : state)
    benchmark::DoNotOptimize(stencil_forces_max_dot(Threads{}, p, b, inc, Walls{}, BodyForce{},
                                                    static_cast<const real*>(nullptr),
                                                    static_cast<const real*>(nullptr)));
  hfbench::report_bandwidth(state, p.n, 108.0, probe_size(p.n), threads);
}
BENCHMARK(BM_stencil_forces)->Apply(lattice_sizes);

// The stencil force at T = float, the kernels' other scalar type (the product runs double).
// Minimal traffic per particle: x, y, fext_x, fext_y, radius read (20 B), fx, fy written
// (8 B), flags 1 B, 3 bonds x (rest 4 + k 4 + broken 1) = 27 B -> 56 B. Also reports the
// error of its forces against the double kernel on the same state, over k a (the unit of
// the relaxation tolerance, max |F| / (k a)) and over the largest double force.
void BM_stencil_forces_float(benchmark::State& state) {
  const LatticeBench l(state);
  const auto& [threads, scope, r, p, b, inc] = l;
  if (inc.lattice.nx == 0) state.SkipWithError("not a perfect lattice");
  FloatLattice fl(r.lattice);
  for (auto _ : state)
    benchmark::DoNotOptimize(stencil_forces_max_dot(
        Threads{}, fl.p, fl.b, inc, WallsT<float>{}, BodyForceT<float>{},
        static_cast<const float*>(nullptr), static_cast<const float*>(nullptr)));
  stencil_forces(Threads{}, p, b, inc, Walls{}, BodyForce{});
  double err = 0, fmax = 0;
  for (index_t q = 0; q < p.n; ++q) {
    if (p.flags[q] & particle_fixed) continue;
    err = std::max({err, std::fabs(fl.fx[q] - p.fx[q]), std::fabs(fl.fy[q] - p.fy[q])});
    fmax = std::max({fmax, std::fabs(p.fx[q]), std::fabs(p.fy[q])});
  }
  state.counters["err_over_ka"] = err / (b.k[0] * b.rest[0]);
  state.counters["err_over_fmax"] = err / fmax;
  hfbench::report_bandwidth(state, p.n, 56.0, probe_size(p.n), threads);
}
BENCHMARK(BM_stencil_forces_float)->Apply(lattice_sizes);

// LatticeBench with the sor colouring.
struct SorBench : LatticeBench {
  Mechanics m;
  const Colouring& c;
  explicit SorBench(const benchmark::State& state)
      : LatticeBench(state),
        m(r.lattice.particles, r.lattice.bonds, MechanicsParams{}),
        c(m.colouring()) {}
};

// One sor sweep (all colours) as relax_sor runs it (Mechanics::sor_order: the colour
// wavefront over blocks of max(bandwidth, 16 384) particles on one thread, colour after colour
// on two); "plain" sweeps colour after colour over the whole lattice on any thread count, the
// same bits with every array streamed once per colour.
// "csr": as relax_sor runs it, with the lattice's stencil forgotten, as on any other bond list
// (each member's force by the CSR gather, four members at a time).
void sor_sweep_bench(benchmark::State& state, bool as_relax_sor, bool csr = false) {
  SorBench s(state);
  ColouringView col = s.m.sor_order();
  if (!as_relax_sor) col.block = 0;
  IncidenceView inc = s.inc;
  if (csr) inc.lattice = {};
  for (auto _ : state)
    benchmark::DoNotOptimize(
        sor_sweep(Threads{}, s.p, s.b, inc, Walls{}, BodyForce{}, col, 1.1, 0.1));
  hfbench::report_bandwidth(state, s.p.n, csr ? 160.0 : 108.0, probe_size(s.p.n), s.threads);
}
void BM_sor_sweep(benchmark::State& state) { sor_sweep_bench(state, true); }
void BM_sor_sweep_plain(benchmark::State& state) { sor_sweep_bench(state, false); }
void BM_sor_sweep_csr(benchmark::State& state) { sor_sweep_bench(state, true, true); }
BENCHMARK(BM_sor_sweep_plain)->Apply(lattice_sizes);
BENCHMARK(BM_sor_sweep)->Apply(lattice_sizes);
BENCHMARK(BM_sor_sweep_csr)->Apply(lattice_sizes);

// One colour class of the sor sweep (the first; a third of the particles): per member.
void BM_sor_colour_sweep(benchmark::State& state) {
  SorBench s(state);
  const index_t count = s.c.first[1] - s.c.first[0];
  for (auto _ : state)
    benchmark::DoNotOptimize(sor_colour_sweep(Threads{}, s.p, s.b, s.inc, Walls{}, BodyForce{},
                                              s.c.members.data(), count, 1.1, 0.1));
  hfbench::report_bandwidth(state, count, 108.0, probe_size(s.p.n), s.threads);
}
BENCHMARK(BM_sor_colour_sweep)->Apply(lattice_sizes);

// The kernel sequence of one CG iteration as relax_cg runs it: two line moves, each followed
// by a force evaluation that also reduces max |F| and F . d (two-pass CSR form, or with
// `stencil` the stencil pass relax_cg takes on a perfect lattice), the preconditioner (with
// both Polak-Ribiere dots) and the direction update (with F . d).
void cg_iteration_bench(benchmark::State& state, bool stencil) {
  const LatticeBench l(state);
  const auto& [threads, scope, r, p, b, inc] = l;
  const Threads sp{};
  std::vector<real> zx(p.n), zy(p.n), dx(p.n), dy(p.n), scale(b.n), diag(p.n);
  lattice_forces(sp, p, b, inc, Walls{}, BodyForce{});
  spring_diagonal(sp, b, inc, diag.data());  // once per relaxation in relax_cg
  precondition(sp, p, b, inc, Walls{}, 1e-12, zx.data(), zy.data(), diag.data());
  update_direction(sp, p, zx.data(), zy.data(), 0.0, dx.data(), dy.data());
  real sign = 1;
  for (auto _ : state) {
    real acc = 0;
    for (int k = 0; k < 2; ++k) {
      move_along(sp, p, dx.data(), dy.data(), 1e-9 * sign);
      MaxDot<real> m;
      if (stencil) {
        m = stencil_forces_max_dot(sp, p, b, inc, Walls{}, BodyForce{}, dx.data(), dy.data());
      } else {
        bond_forces(sp, p, b, scale.data());
        m = gather_bond_forces_max_dot(sp, p, b, inc, scale.data(), Walls{}, BodyForce{},
                                       dx.data(), dy.data());
      }
      acc += m.max + m.dot;
    }
    const PreconditionDots<real> pd =
        precondition(sp, p, b, inc, Walls{}, 1e-12, zx.data(), zy.data(), diag.data());
    acc += pd.new_z + pd.old_z;
    acc += update_direction(sp, p, zx.data(), zy.data(), 0.5, dx.data(), dy.data()).dot;
    sign = -sign;
    benchmark::DoNotOptimize(acc);
  }
  hfbench::report_bandwidth(state, p.n, stencil ? 490.0 : 738.0, probe_size(p.n), threads);
}
void BM_cg_iteration(benchmark::State& state) { cg_iteration_bench(state, false); }
void BM_cg_iteration_stencil(benchmark::State& state) { cg_iteration_bench(state, true); }
BENCHMARK(BM_cg_iteration_stencil)->Apply(lattice_sizes);
BENCHMARK(BM_cg_iteration)->Apply(lattice_sizes);

// BENCH-R1 time to solution: relax from the reference state to max|F|/(k a) < 1e-8.
void BM_bench_r1(benchmark::State& state) {
  const auto nx = static_cast<index_t>(state.range(0));
  const auto scheme = state.range(1) == 0 ? RelaxScheme::sor : RelaxScheme::cg;
  const int threads = static_cast<int>(state.range(2));
  hfbench::ThreadScope scope(threads);
  RelaxReport rep;
  real ux = 0, energy = 0;
  for (auto _ : state) {
    state.PauseTiming();
    BenchR1 r = make_bench_r1(nx);
    MechanicsParams mp;
    mp.scheme = scheme;
    mp.tolerance = 1e-8;
    mp.max_iterations = 1000000;
    Mechanics m(r.lattice.particles, r.lattice.bonds, mp);
    state.ResumeTiming();
    rep = m.relax();
    state.PauseTiming();
    ux = r.lattice.particles.x[r.probe] - r.X[r.probe];
    energy = bench_r1_energy(r);
    state.ResumeTiming();
  }
  state.SetLabel(to_string(scheme));
  state.counters["converged"] = rep.converged;
  state.counters["iterations"] = rep.iterations;
  state.counters["force_evals"] = rep.force_evaluations;
  state.counters["residual"] = rep.residual;
  state.counters["disp_crit_iter"] = rep.displacement_criterion_iteration;
  state.counters["probe_ux"] = ux;
  state.counters["energy"] = energy;
  hfbench::report_clock(state);
}
BENCHMARK(BM_bench_r1)
    ->ArgNames({"nx", "scheme", "threads"})
    ->ArgsProduct({{100}, {0, 1}, {1, 2}})
    ->Args({316, 1, 1})
    ->Args({316, 1, 2})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The long cases (minutes each; tools/bench_compare.py runs them with --all): sor on the
// 115 340-particle lattice, cg on the 1.16e6-particle one.
void BM_bench_r1_long(benchmark::State& state) { BM_bench_r1(state); }
BENCHMARK(BM_bench_r1_long)
    ->ArgNames({"nx", "scheme", "threads"})
    ->Args({316, 0, 2})
    ->Args({1000, 1, 1})
    ->Args({1000, 1, 2})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
