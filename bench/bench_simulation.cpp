// The coupled step end to end, and the proof that a scene runs only the physics it needs:
// a dry lattice step (no [fluid], no [gravity]) against exactly the lattice kernels it runs
// (advance the walls, relax), on the same state, in the same run. Their ratio should be ~1.
// Also the point-source scene per coupled step and end to end.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "hydrofrac/core/io/progress.hpp"
#include "hydrofrac/core/mechanics.hpp"
#include "hydrofrac/core/run.hpp"
#include "hydrofrac/core/scene/scene_io.hpp"
#include "hydrofrac/core/simulation.hpp"
#include "roofline.hpp"

namespace {

hf::Scene dry_scene(hf::index_t nx) {
  hf::Scene s = hf::parse_scene_string(R"(
[scene]
name = "dry-compression"
[lattice]
width = 1000.0
height = 1000.0
[relaxation]
scheme = "cg"
tolerance = 1e-8
[breaking]
enabled = false
[loading]
mode = "compression"
strain_rate = 1e-12
[time]
dt = 86400.0
steps = 1000000
)",
                                       "dry.toml");
  s.lattice.nx = nx;
  return s;
}

void BM_dry_step(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(1));
  hfbench::ThreadScope scope(threads);
  hf::Simulation sim(dry_scene(static_cast<hf::index_t>(state.range(0))));
  double evals = 0;
  for (auto _ : state) evals += sim.step().force_evaluations;
  state.counters["force_evals_per_step"] = evals / state.iterations();
  state.counters["has_grid"] = sim.has_fluid();
  hfbench::report_clock(state);
}

// The same work through the lattice API alone.
void BM_dry_kernels(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(1));
  hfbench::ThreadScope scope(threads);
  const hf::Scene s = dry_scene(static_cast<hf::index_t>(state.range(0)));
  hf::Lattice L = hf::lattice_in_box(s.lattice.nx, s.lattice.width, s.lattice.height,
                                     hf::spring_stiffness(s.lattice), 1e300);
  hf::Mechanics m(L.particles, L.bonds, hf::mechanics_params(s, L));
  m.set_compression(s.loading.strain_rate);
  double evals = 0;
  for (auto _ : state) {
    m.advance_walls(s.time.dt);
    evals += m.relax().force_evaluations;
  }
  state.counters["force_evals_per_step"] = evals / state.iterations();
  hfbench::report_clock(state);
}

BENCHMARK(BM_dry_step)->ArgNames({"nx", "threads"})->ArgsProduct({{100, 316}, {1, 2}})
    ->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_dry_kernels)->ArgNames({"nx", "threads"})->ArgsProduct({{100, 316}, {1, 2}})
    ->UseRealTime()->Unit(benchmark::kMillisecond);

// One coupled step of the point-source scene at nx (deposit, ADI, seepage, relaxation),
// breaking off so every step does the same kind of work. At the paper's size this is the
// launch-overhead check: 2 threads must at least match 1 (which runs every loop serially).
void BM_point_source_step(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(1));
  hfbench::ThreadScope scope(threads);
  hf::Scene s = hf::load_scene("point-source");
  s.lattice.nx = state.range(0);
  s.breaking.enabled = false;
  hf::Simulation sim(s);
  double evals = 0;
  for (auto _ : state) evals += sim.step().force_evaluations;
  state.counters["particles"] = sim.particles().size();
  state.counters["force_evals_per_step"] = evals / static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations());
  hfbench::report_clock(state);
}
BENCHMARK(BM_point_source_step)->ArgNames({"nx", "threads"})->ArgsProduct({{100}, {1, 2}})
    ->UseRealTime()->Unit(benchmark::kMillisecond);
// Long: the 10^6-particle scene (tools/bench_compare.py --all).
void BM_point_source_step_long(benchmark::State& state) { BM_point_source_step(state); }
BENCHMARK(BM_point_source_step_long)->ArgNames({"nx", "threads"})
    ->ArgsProduct({{1000}, {1, 2}})->Iterations(3)->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The default point-source scene end to end, as `hydrofrac run point-source` does it
// (snapshots, pictures, checkpoints into a temporary run directory): its first `steps`
// steps (150: past the first fractures), or all 1200 in the long variant.
void BM_point_source_run(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(1));
  hfbench::ThreadScope scope(threads);
  const hf::Scene s = hf::load_scene("point-source");
  const auto dir = std::filesystem::temp_directory_path() / "hydrofrac-bench-run";
  hf::RunOptions o;
  o.out = dir;
  o.force = true;
  o.steps = state.range(0);
  o.progress = hf::io::ProgressMode::quiet;
  for (auto _ : state) {
    if (hf::run_scene(s, o) != hf::RunStatus::completed) state.SkipWithError("run failed");
  }
  std::filesystem::remove_all(dir);
  const double steps = static_cast<double>(state.range(0));
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["steps"] = steps;
  hfbench::report_clock(state);
}
BENCHMARK(BM_point_source_run)->ArgNames({"steps", "threads"})->ArgsProduct({{150}, {1, 2}})
    ->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
void BM_point_source_run_long(benchmark::State& state) { BM_point_source_run(state); }
BENCHMARK(BM_point_source_run_long)->ArgNames({"steps", "threads"})
    ->ArgsProduct({{1200}, {2}})->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace
