// Memory: peak resident bytes per particle of the point-source scene's state (lattice,
// bonds, incidence, relaxation scratch, grid, coupling, pressure solver) at 10^6 particles
// (nx = 1000, its 501^2 grid), and the default scene's peak resident set (nx = 100).
// Measured from /proc/self: the peak is reset to the current resident set, the simulation
// is built and stepped, and the growth of the peak is what it needed. Each benchmark runs
// once, first thing in its own process (this executable), so freed memory of other
// benchmarks cannot hide allocations.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include "hydrofrac/core/scene/scene_io.hpp"
#include "hydrofrac/core/simulation.hpp"
#include "resident_memory.hpp"

namespace {

// The point-source scene at nx; `steps` coupled steps with a loose relaxation tolerance
// (memory does not depend on how far a relaxation iterates).
void measure(benchmark::State& state, hf::index_t nx, int steps) {
  hf::Scene s = hf::load_scene("point-source");
  s.lattice.nx = nx;
  s.relaxation.tolerance = 1e-3;
  // Fixed mmap threshold: large arrays always come from (and return to) the kernel, so a
  // second measurement in the process is not hidden by the first one's freed heap.
  mallopt(M_MMAP_THRESHOLD, 128 * 1024);
  for (auto _ : state) {
    malloc_trim(0);
    const std::size_t before = hfbench::resident_bytes();
    hfbench::reset_peak_resident();
    double particles = 0, bonds = 0, nodes = 0;
    {
      hf::Simulation sim(s);
      for (int k = 0; k < steps; ++k) sim.step();
      particles = static_cast<double>(sim.particles().size());
      bonds = static_cast<double>(sim.bonds().size());
      nodes = sim.grid() ? static_cast<double>(sim.grid()->size()) : 0.0;
    }
    const std::size_t peak = hfbench::peak_resident_bytes();
    const double grown = static_cast<double>(peak > before ? peak - before : 0);
    state.counters["particles"] = particles;
    state.counters["bonds"] = bonds;
    state.counters["grid_nodes"] = nodes;
    state.counters["peak_MB"] = static_cast<double>(peak) / 1e6;
    state.counters["state_MB"] = grown / 1e6;
    state.counters["bytes_per_particle"] = grown / particles;
  }
}

void BM_memory_point_source_scene(benchmark::State& state) { measure(state, 100, 20); }
BENCHMARK(BM_memory_point_source_scene)->Iterations(1)->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_memory_per_particle(benchmark::State& state) { measure(state, 1000, 2); }
BENCHMARK(BM_memory_per_particle)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
