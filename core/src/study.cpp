#include "hydrofrac/core/study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "hydrofrac/core/bench_r1.hpp"
#include "hydrofrac/core/elastic_constants.hpp"
#include "hydrofrac/core/io/atomic_file.hpp"
#include "hydrofrac/core/io/csv_writer.hpp"
#include "hydrofrac/core/io/xy_plot.hpp"
#include "hydrofrac/core/lithostatic_stress.hpp"
#include "hydrofrac/core/mechanics.hpp"
#include "hydrofrac/core/pressure_solver.hpp"
#include "hydrofrac/core/scene/scene_io.hpp"
#include "hydrofrac/core/simulation.hpp"

namespace hf {

namespace {

using clock_type = std::chrono::steady_clock;
namespace fs = std::filesystem;

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0e", v);
  return buf;
}

// A CSV number: empty when not measured (NaN).
std::string csv_number(double v, const char* fmt = "%.6g") {
  if (std::isnan(v)) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// A Markdown error cell: "-" when not measured (NaN).
std::string md_error(double v) { return std::isnan(v) ? "-" : csv_number(v, "%.2e"); }

double rel_l2(const std::vector<real>& a, const std::vector<real>& ref) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num += (a[i] - ref[i]) * (a[i] - ref[i]);
    den += ref[i] * ref[i];
  }
  return den > 0 ? std::sqrt(num / den) : std::sqrt(num);
}

// ---------------------------------------------------------------- relaxation (BENCH-R1)

struct R1Result {
  std::vector<real> u;  // displacements, x then y
  RelaxReport report;
  double wall = 0;
};

R1Result relax_r1(index_t nx, RelaxScheme scheme, real tol) {
  BenchR1 r1 = make_bench_r1(nx);
  MechanicsParams mp;
  mp.scheme = scheme;
  mp.tolerance = tol;
  mp.max_iterations = 2000000;
  Mechanics m(r1.lattice.particles, r1.lattice.bonds, mp);
  const auto t0 = clock_type::now();
  R1Result r;
  r.report = m.relax();
  r.wall = seconds_since(t0);
  const auto& p = r1.lattice.particles;
  for (index_t q = 0; q < p.size(); ++q) r.u.push_back(p.x[q] - r1.X[q]);
  for (index_t q = 0; q < p.size(); ++q) r.u.push_back(p.y[q] - r1.Y[q]);
  return r;
}

void relaxation_group(const StudyOptions& o, std::vector<StudyRow>& rows,
                      const std::function<void(const std::string&)>& log) {
  const index_t nx = 100;
  log("relaxation: reference equilibrium of BENCH-R1 nx = 100 (cg to 1e-11)");
  const R1Result ref = relax_r1(nx, RelaxScheme::cg, 1e-11);
  const std::vector<real> tols = o.quick ? std::vector<real>{1e-4, 1e-6, 1e-8}
                                         : std::vector<real>{1e-4, 1e-6, 1e-8, 1e-10};
  for (RelaxScheme s : {RelaxScheme::cg, RelaxScheme::sor}) {
    for (real tol : tols) {
      log(std::string("relaxation: ") + to_string(s) + " tolerance " + sci(tol));
      const R1Result r = relax_r1(nx, s, tol);
      StudyRow row;
      row.group = "relaxation";
      row.knob = to_string(s);
      row.setting = sci(tol);
      row.wall_s = r.wall;
      row.force_evaluations = r.report.force_evaluations;
      row.error = rel_l2(r.u, ref.u);
      row.error_measure = "displacement L2 vs converged equilibrium (BENCH-R1 nx=100)";
      rows.push_back(row);
    }
  }
}

// ---------------------------------------------------------------- diffusion (exact)

// 2D Gaussian pulse, D = 1 on [-2, 2]^2 with P = 0 held on the sides, from t0 = 0.01 to
// 0.02: P = t0/(t0+t) exp(-r^2 / (4 D (t0 + t))).
constexpr double diffusion_t_end = 0.01;

double pulse(double x, double y, double t) {
  const double t0 = 0.01;
  return t0 / (t0 + t) * std::exp(-(x * x + y * y) / (4 * (t0 + t)));
}

// The pulse on N cells after `steps` steps of `scheme`; P at t_end.
std::vector<real> diffusion_solve(index_t N, int steps, AdiScheme scheme, double* wall) {
  const double mu = 1e-3, beta = 4.5e-10, phi = 0.2, D = 1.0, dx = 4.0 / N;
  PressureGrid g(N + 1, N + 1, dx, -2.0, -2.0);
  for (auto& v : g.porosity) v = phi;
  for (auto& v : g.permeability) v = D * mu * phi * beta;
  for (index_t j = 0; j <= N; ++j)
    for (index_t i = 0; i <= N; ++i) g.P[g.node(i, j)] = pulse(-2 + i * dx, -2 + j * dx, 0);
  FluidParams f;
  f.mu = mu, f.beta = beta;
  BoundaryConditions bc;
  bc.west = bc.east = bc.south = bc.north = SideBC::dirichlet(0.0);
  PressureSolverOptions opt;
  opt.scheme = scheme;
  PressureSolver solver(f, bc, {}, opt);
  const double dt = diffusion_t_end / steps;
  const auto t0 = clock_type::now();
  for (int n = 0; n < steps; ++n) solver.step(g.view(), dt, n * dt);
  if (wall) *wall = seconds_since(t0);
  return {g.P.begin(), g.P.end()};
}

std::vector<real> pulse_exact(index_t N) {
  const double dx = 4.0 / N;
  std::vector<real> e(static_cast<std::size_t>(N + 1) * (N + 1));
  for (index_t j = 0; j <= N; ++j)
    for (index_t i = 0; i <= N; ++i)
      e[static_cast<std::size_t>(j) * (N + 1) + i] = pulse(-2 + i * dx, -2 + j * dx, diffusion_t_end);
  return e;
}

void diffusion_group(const StudyOptions& o, std::vector<StudyRow>& rows,
                     const std::function<void(const std::string&)>& log) {
  const index_t N = o.quick ? 80 : 160;
  const std::vector<int> steps = o.quick ? std::vector<int>{2, 5, 10, 20, 40}
                                         : std::vector<int>{2, 5, 10, 20, 40, 80, 160};
  // The time-step error alone: against the same grid stepped 20x finer than the finest.
  log("diffusion: reference of the time error (" + std::to_string(20 * steps.back()) + " steps)");
  const std::vector<real> fine = diffusion_solve(N, 20 * steps.back(), AdiScheme::rannacher, nullptr);
  auto row = [](const std::string& knob, const std::string& setting, double wall, int n,
                index_t cells, double err, const std::string& measure) {
    StudyRow r;
    r.group = "diffusion", r.knob = knob, r.setting = setting, r.wall_s = wall;
    r.adi_steps = n, r.error = err, r.error_measure = measure;
    r.node_updates = static_cast<double>(n) * (cells + 1) * (cells + 1);
    return r;
  };
  for (auto [scheme, name] : {std::pair{AdiScheme::peaceman_rachford, "pr"},
                              {AdiScheme::rannacher, "rannacher"},
                              {AdiScheme::backward_euler, "be"}}) {
    for (int n : steps) {
      const double alpha = (diffusion_t_end / n) / (2 * (4.0 / N) * (4.0 / N));  // D = 1
      char setting[64];
      std::snprintf(setting, sizeof setting, "%d steps (alpha %.3g)", n, alpha);
      log(std::string("diffusion: ") + name + " " + setting);
      double wall = 0;
      const auto P = diffusion_solve(N, n, scheme, &wall);
      rows.push_back(row(name, setting, wall, n, N, rel_l2(P, fine),
                         "pressure L2 time error (Gaussian pulse, " + std::to_string(N) +
                             " cells, vs 20x finer dt); grid curve: vs exact"));
    }
  }
  // The grid error alone: against the exact pulse at a fine time step.
  for (index_t n : {index_t(20), index_t(40), index_t(80), index_t(160)}) {
    if (o.quick && n > 80) break;
    log("diffusion: grid " + std::to_string(n) + " cells");
    double wall = 0;
    const auto P = diffusion_solve(n, 400, AdiScheme::rannacher, &wall);
    rows.push_back(row("grid (400 steps)", std::to_string(n) + " cells", wall, 400, n,
                       rel_l2(P, pulse_exact(n)), "pressure L2 vs exact pulse"));
  }
}

// ---------------------------------------------------------------- lattice groups (exact)

// Runs `measure(scheme, tolerance, row)` for each relaxation scheme and each tolerance
// (max |F| / (k a), 1e-4 to 1e-10) of an exact-solution lattice group, timing it: measure
// fills the row's errors and returns its relaxation's report (for the force evaluations).
template <class Measure>
void lattice_tolerance_sweep(const char* group, std::vector<StudyRow>& rows,
                             const std::function<void(const std::string&)>& log,
                             Measure measure) {
  for (RelaxScheme scheme : {RelaxScheme::cg, RelaxScheme::sor}) {
    for (real tol : {1e-4, 1e-6, 1e-8, 1e-10}) {
      log(std::string(group) + ": " + to_string(scheme) + " tolerance " + sci(tol));
      StudyRow row;
      row.group = group;
      row.knob = to_string(scheme);
      row.setting = sci(tol);
      const auto t0 = clock_type::now();
      const RelaxReport rep = measure(scheme, tol, row);
      row.wall_s = seconds_since(t0);
      row.force_evaluations = rep.force_evaluations;
      rows.push_back(row);
    }
  }
}

// The uniaxial squeeze (strain 1e-4, rows horizontal, walls top and bottom) relaxed by each
// scheme to each tolerance: E_2D and nu_2D of the interior against 2k/sqrt(3) and 1/3.
// A tolerance near the imposed strain leaves the interior barely loaded.
void elastic_group(const StudyOptions&, std::vector<StudyRow>& rows,
                   const std::function<void(const std::string&)>& log) {
  lattice_tolerance_sweep("elastic", rows, log, [](RelaxScheme scheme, real tol, StudyRow& row) {
    UniaxialTest t;
    t.along_y = true;
    t.scheme = scheme;
    t.tolerance = tol;
    t.max_iterations = 2000000;
    const UniaxialResult u = uniaxial_squeeze(t);
    row.young_error = std::fabs(u.E / lattice_young_modulus(t.k) - 1);
    row.poisson_error = std::fabs(u.nu / lattice_poisson_ratio - 1);
    row.error = row.young_error;
    row.error_measure = "|E/E_2D - 1| of a uniaxially squeezed block (strain 1e-4, " +
                        std::to_string(u.interior) + " interior particles); also nu vs 1/3";
    return u.relax;
  });
}

// The gravity column (40 x 60, fixed sides and bottom) relaxed by each scheme to each
// tolerance: sigma_v against rho_eff g z and sigma_h / sigma_v against 1/3. The buoyant
// weight of one particle is 1.3e-5 k a, so a tolerance above that leaves the column
// unloaded (error 1).
void lithostatic_group(const StudyOptions&, std::vector<StudyRow>& rows,
                       const std::function<void(const std::string&)>& log) {
  lattice_tolerance_sweep("lithostatic", rows, log, [](RelaxScheme scheme, real tol, StudyRow& row) {
    GravityColumnTest t;
    t.scheme = scheme;
    t.tolerance = tol;
    t.max_iterations = 2000000;
    const GravityColumnResult c = settle_gravity_column(t);
    row.sigma_v_error = c.measure.worst_sigma_v;
    // An unloaded column (sigma_v error near 1) has no meaningful sigma_h / sigma_v.
    if (c.measure.worst_sigma_v < 0.5)
      row.stress_ratio_error = std::fabs(c.measure.mean_ratio / lattice_poisson_ratio - 1);
    row.error = row.sigma_v_error;
    row.error_measure = "max |sigma_v / (rho_eff g z) - 1| in a gravity column (" +
                        std::to_string(c.measure.n) +
                        " interior particles); also mean sigma_h/sigma_v vs 1/3";
    return c.relax;
  });
}

// ---------------------------------------------------------------- coupled (reference run)

struct CoupledResult {
  bool ok = true;
  std::string failure;
  double wall = 0, force_evals = 0, adi_steps = 0;
  std::vector<std::uint8_t> broken;
  double first_failure = -1;
  std::vector<real> P, ux_uy;
  index_t grid_nx = 0;
  real grid_dx = 0;
  FractureStats stats;  // what `hydrofrac analyze` reports of the final state
};

CoupledResult run_coupled(const Scene& scene) {
  CoupledResult r;
  const auto t0 = clock_type::now();
  try {
    Simulation sim(scene);
    for (std::int64_t n = 0; n < scene.time.steps; ++n) {
      const StepRecord rec = sim.step();
      r.force_evals += rec.force_evaluations;
      if (sim.has_fluid()) r.adi_steps += static_cast<double>(scene.fluid.substeps);
      if (r.first_failure < 0 && rec.broken_total > 0) r.first_failure = rec.time;
    }
    r.broken = sim.bonds().broken;
    const auto [xs, ys] = sim.source_position();
    r.stats = fracture_stats(sim.particles(), sim.bonds(), xs, ys, sim.breaks_per_step());
    const auto& p = sim.particles();
    std::vector<real> ux, uy;
    sim.displacements(ux, uy);
    r.ux_uy = ux;
    r.ux_uy.insert(r.ux_uy.end(), uy.begin(), uy.end());
    if (const PressureGrid* g = sim.grid()) {
      r.P.assign(g->P.begin(), g->P.end());
      r.grid_nx = g->nx();
      r.grid_dx = g->spacing();
    }
  } catch (const std::exception& e) {
    r.ok = false;
    r.failure = e.what();
  }
  r.wall = seconds_since(t0);
  return r;
}

// Relative L2 difference of two grids' P on the nodes they share (one spacing a multiple of
// the other, both grids starting at the origin).
double pressure_difference(const CoupledResult& a, const CoupledResult& ref) {
  if (a.P.empty() || ref.P.empty()) return 0;
  const bool a_coarse = a.grid_dx >= ref.grid_dx;
  const CoupledResult& c = a_coarse ? a : ref;
  const CoupledResult& f = a_coarse ? ref : a;
  const auto m = static_cast<index_t>(std::lround(c.grid_dx / f.grid_dx));
  const index_t cny = static_cast<index_t>(c.P.size()) / c.grid_nx;
  std::vector<real> va, vr;
  for (index_t j = 0; j < cny; ++j)
    for (index_t i = 0; i < c.grid_nx; ++i) {
      const std::size_t ci = static_cast<std::size_t>(j) * c.grid_nx + i;
      const std::size_t fi = static_cast<std::size_t>(j * m) * f.grid_nx + i * m;
      if (fi >= f.P.size()) continue;
      va.push_back(a_coarse ? c.P[ci] : f.P[fi]);
      vr.push_back(a_coarse ? f.P[fi] : c.P[ci]);
    }
  return rel_l2(va, vr);
}

double jaccard(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  double both = 0, any = 0;
  for (std::size_t e = 0; e < a.size(); ++e) {
    both += a[e] && b[e];
    any += a[e] || b[e];
  }
  return any > 0 ? both / any : 1.0;
}

void coupled_group(const StudyOptions& o, std::vector<StudyRow>& rows,
                   const std::function<void(const std::string&)>& log) {
  Scene base = load_scene(o.scene);
  if (sweep_size(base) > 0) base = sweep_variant(base, 0);
  if (o.nx > 0) base.lattice.nx = o.nx;
  else if (o.quick) base.lattice.nx = 50;
  if (o.steps > 0) base.time.steps = o.steps;
  else if (o.quick) base.time.steps = std::max<std::int64_t>(1, base.time.steps * 6 / 10);
  base.relaxation.scheme = RelaxationScheme::cg;
  base.breaking.mode = BreakingMode::single;
  base.fluid.substeps = 1;
  base.fluid.coefficients = CoefficientUpdate::lagged;
  const real default_tol = base.relaxation.tolerance;
  const real ref_tol = o.quick ? 1e-8 : 1e-10;

  Scene ref_scene = base;
  ref_scene.relaxation.tolerance = ref_tol;
  log("coupled: reference run of '" + base.scene.name + "' (nx = " +
      std::to_string(base.lattice.nx) + ", " + std::to_string(base.time.steps) +
      " steps, cg to " + sci(ref_tol) + ", single, lagged, 1 substep)");
  const CoupledResult ref = run_coupled(ref_scene);
  if (!ref.ok) throw SimulationError("study: the reference run failed: " + ref.failure);

  auto measure = [&](const std::string& knob, const std::string& setting, const Scene& s) {
    log("coupled: " + knob + " = " + setting);
    const CoupledResult r = run_coupled(s);
    StudyRow row;
    row.group = "coupled";
    row.knob = knob;
    row.setting = setting;
    row.wall_s = r.wall;
    row.force_evaluations = r.force_evals;
    row.adi_steps = r.adi_steps;
    row.error_measure = r.ok ? "1 - Jaccard of broken springs vs reference run"
                             : "run failed: " + r.failure;
    row.broken_ref = static_cast<double>(std::count(ref.broken.begin(), ref.broken.end(), 1));
    row.first_failure_ref = ref.first_failure;
    row.stats_ref = ref.stats;
    if (r.ok) {
      row.stats = r.stats;
      row.broken = static_cast<double>(std::count(r.broken.begin(), r.broken.end(), 1));
      row.first_failure = r.first_failure;
      row.jaccard = r.broken.size() == ref.broken.size() ? jaccard(r.broken, ref.broken) : 0;
      row.error = 1 - row.jaccard;
      row.pressure_l2 = pressure_difference(r, ref);
      row.displacement_l2 =
          r.ux_uy.size() == ref.ux_uy.size() ? rel_l2(r.ux_uy, ref.ux_uy) : NAN;
    } else {
      row.error = NAN;
    }
    rows.push_back(row);
  };

  {  // the reference itself, for its cost
    StudyRow row;
    row.group = "coupled";
    row.knob = "reference";
    row.setting = "cg " + sci(ref_tol);
    row.wall_s = ref.wall;
    row.force_evaluations = ref.force_evals;
    row.adi_steps = ref.adi_steps;
    row.broken = row.broken_ref = static_cast<double>(std::count(ref.broken.begin(), ref.broken.end(), 1));
    row.first_failure = row.first_failure_ref = ref.first_failure;
    row.stats = row.stats_ref = ref.stats;
    row.error_measure = "reference";
    rows.push_back(row);
  }
  for (real tol : {1e-4, 1e-5, 1e-6, 1e-7}) {
    if (tol <= ref_tol) continue;
    Scene s = base;
    s.relaxation.tolerance = tol;
    measure("cg tolerance", sci(tol), s);
  }
  if (!o.quick) {
    Scene s = base;
    s.relaxation.scheme = RelaxationScheme::sor;
    s.relaxation.tolerance = default_tol;
    measure("sor tolerance", sci(default_tol), s);
  }
  {
    Scene s = ref_scene;
    s.breaking.mode = BreakingMode::batch;
    measure("breaking", "batch", s);
  }
  for (int m : {2, 4}) {
    Scene s = ref_scene;
    s.time.dt *= m;
    s.time.steps = std::max<std::int64_t>(1, ref_scene.time.steps / m);
    measure("dt", "x" + std::to_string(m), s);
  }
  for (int sub : {2, 4}) {
    Scene s = ref_scene;
    s.fluid.substeps = sub;
    measure("ADI substeps", std::to_string(sub), s);
  }
  {
    Scene s = ref_scene;
    s.fluid.coefficients = CoefficientUpdate::extrapolated;
    measure("coefficients", "extrapolated", s);
  }
  for (real ratio : {1.0, 4.0}) {
    Scene s = ref_scene;
    s.fluid.grid_ratio = ratio;
    char buf[16];
    std::snprintf(buf, sizeof buf, "%g", ratio);
    measure("grid ratio", buf, s);
  }
}

}  // namespace

std::vector<StudyRow> run_study(const StudyOptions& o,
                                const std::function<void(const std::string&)>& log_in) {
  const auto log = [&](const std::string& s) {
    if (log_in) log_in(s);
  };
  using Group = void (*)(const StudyOptions&, std::vector<StudyRow>&,
                         const std::function<void(const std::string&)>&);
  const std::pair<const char*, Group> groups[] = {
      {"relaxation", relaxation_group}, {"diffusion", diffusion_group},
      {"elastic", elastic_group},       {"lithostatic", lithostatic_group},
      {"coupled", coupled_group}};
  for (const auto& g : o.groups) {
    if (std::none_of(std::begin(groups), std::end(groups),
                     [&](const auto& known) { return g == known.first; }))
      throw std::invalid_argument("study: unknown group '" + g + "'");
  }
  std::vector<StudyRow> rows;
  for (const auto& [name, run] : groups) {
    if (o.groups.empty() || std::find(o.groups.begin(), o.groups.end(), name) != o.groups.end())
      run(o, rows, log);
  }
  return rows;
}

std::string write_study(const fs::path& dir, const std::vector<StudyRow>& rows) {
  fs::create_directories(dir);
  {
    std::string csv =
        "group,knob,setting,wall_s,force_evaluations,adi_steps,error,error_measure,"
        "young_error,poisson_error,sigma_v_error,stress_ratio_error,broken,"
        "broken_ref,first_failure_s,first_failure_ref_s,jaccard,pressure_l2,displacement_l2,"
        "anisotropy,anisotropy_ref,principal_deg,principal_deg_ref,extent_x_m,extent_x_ref_m,"
        "extent_y_m,extent_y_ref_m,episodes,episodes_ref,clusters,clusters_ref\n";
    char buf[512];
    for (const auto& r : rows) {
      std::snprintf(buf, sizeof buf, "%s,%s,%s,%.6g,%.17g,%.17g,%.6g,\"%s\",", r.group.c_str(),
                    r.knob.c_str(), r.setting.c_str(), r.wall_s, r.force_evaluations,
                    r.adi_steps, r.error, r.error_measure.c_str());
      csv += buf;
      for (double v : {r.young_error, r.poisson_error, r.sigma_v_error, r.stress_ratio_error})
        csv += csv_number(v) + ",";
      std::snprintf(buf, sizeof buf, "%g,%g,%.9g,%.9g,%.6g,%.6g,%.6g", r.broken, r.broken_ref,
                    r.first_failure, r.first_failure_ref, r.jaccard, r.pressure_l2,
                    r.displacement_l2);
      csv += buf;
      // The coupled runs' fracture statistics and the reference's; empty in other groups.
      const bool coupled = r.group == "coupled";
      const auto stat = [&](double v) { return "," + (coupled ? csv_number(v) : ""); };
      const FractureStats &f = r.stats, &g = r.stats_ref;
      csv += stat(f.anisotropy) + stat(g.anisotropy) + stat(f.principal_deg) +
             stat(g.principal_deg) + stat(f.width) + stat(g.width) + stat(f.height) +
             stat(g.height) + stat(f.episodes) + stat(g.episodes) + stat(f.clusters) +
             stat(g.clusters) + "\n";
    }
    io::atomic_write_file(dir / "study.csv", csv);
  }
  // One Markdown table per group: its columns, and the row of a StudyRow.
  struct Table {
    const char* group;
    const char* header;
    std::string (*row)(const StudyRow&);
  };
  static const auto cells = [](const char* fmt, auto... v) {
    char buf[512];
    std::snprintf(buf, sizeof buf, fmt, v...);
    return std::string(buf);
  };
  const Table tables[] = {
      {"relaxation", "| knob | setting | wall [s] | force evals | error |\n|---|---|---:|---:|---:|\n",
       [](const StudyRow& r) {
         return cells("| %s | %s | %.3g | %.0f | %.2e |\n", r.knob.c_str(), r.setting.c_str(),
                      r.wall_s, r.force_evaluations, r.error);
       }},
      {"diffusion", "| knob | setting | wall [s] | ADI steps | error |\n|---|---|---:|---:|---:|\n",
       [](const StudyRow& r) {
         return cells("| %s | %s | %.3g | %.0f | %.2e |\n", r.knob.c_str(), r.setting.c_str(),
                      r.wall_s, r.adi_steps, r.error);
       }},
      {"elastic", "| scheme | tolerance | wall [s] | force evals | E error | nu error |\n|---|---|---:|---:|---:|---:|\n",
       [](const StudyRow& r) {
         return cells("| %s | %s | %.3g | %.0f | %s | %s |\n", r.knob.c_str(),
                      r.setting.c_str(), r.wall_s, r.force_evaluations,
                      md_error(r.young_error).c_str(), md_error(r.poisson_error).c_str());
       }},
      {"lithostatic", "| scheme | tolerance | wall [s] | force evals | sigma_v error | sigma_h/sigma_v error |\n|---|---|---:|---:|---:|---:|\n",
       [](const StudyRow& r) {
         return cells("| %s | %s | %.3g | %.0f | %s | %s |\n", r.knob.c_str(),
                      r.setting.c_str(), r.wall_s, r.force_evaluations,
                      md_error(r.sigma_v_error).c_str(), md_error(r.stress_ratio_error).c_str());
       }},
      {"coupled", "| knob | setting | wall [s] | force evals | ADI steps | broken (ref) | first failure [s] (ref) | Jaccard | P L2 | u L2 |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
       [](const StudyRow& r) {
         return cells("| %s | %s | %.3g | %.0f | %.0f | %.0f (%.0f) | %.4g (%.4g) | %.3f | %.2e | %.2e |\n",
                      r.knob.c_str(), r.setting.c_str(), r.wall_s, r.force_evaluations,
                      r.adi_steps, r.broken, r.broken_ref, r.first_failure, r.first_failure_ref,
                      r.jaccard, r.pressure_l2, r.displacement_l2);
       }},
  };
  std::string md;
  for (const Table& t : tables) {
    if (std::none_of(rows.begin(), rows.end(), [&](const StudyRow& r) { return r.group == t.group; }))
      continue;
    md += std::string("\n### ") + t.group + "\n\n" + t.header;
    std::string measure;
    for (const auto& r : rows) {
      if (r.group != t.group) continue;
      if (measure.empty() && r.knob != "reference") measure = r.error_measure;
      md += t.row(r);
    }
    md += "\nError: " + measure + ".\n";
  }
  if (std::any_of(rows.begin(), rows.end(), [](const StudyRow& r) { return r.group == "coupled"; })) {
    // The `analyze` statistics of each coupled run, the reference's in parentheses.
    md += "\n### coupled: fracture statistics (`hydrofrac analyze`) vs reference\n\n"
          "| knob | setting | anisotropy (ref) | direction [deg] (ref) | extent x × y [m] (ref) | episodes (ref) | clusters (ref) |\n"
          "|---|---|---:|---:|---:|---:|---:|\n";
    for (const auto& r : rows) {
      if (r.group != "coupled") continue;
      const FractureStats &f = r.stats, &g = r.stats_ref;
      md += cells("| %s | %s | %.3f (%.3f) | %.0f (%.0f) | %.0f × %.0f (%.0f × %.0f) | %d (%d) | %d (%d) |\n",
                  r.knob.c_str(), r.setting.c_str(), f.anisotropy, g.anisotropy, f.principal_deg,
                  g.principal_deg, f.width, f.height, g.width, g.height,
                  static_cast<int>(f.episodes), static_cast<int>(g.episodes),
                  static_cast<int>(f.clusters), static_cast<int>(g.clusters));
    }
  }
  md += "\nFloat vs double: not a knob; every field is double (hf::real) and only the bond "
        "strengths are stored in float (a drawn threshold, rounded by at most 6e-8).\n";
  io::atomic_write_file(dir / "study.md", md);

  // Error versus cost, one curve per knob.
  struct Plot {
    const char* group;
    const char* file;
    const char* xlabel;
    const char* ylabel;
    double StudyRow::*x;
    double StudyRow::*y;
  };
  const Plot plots[] = {
      {"relaxation", "relaxation.png", "force evaluations", "displacement L2 error",
       &StudyRow::force_evaluations, &StudyRow::error},
      {"diffusion", "diffusion.png", "ADI node updates (steps x nodes)", "pressure L2 error",
       &StudyRow::node_updates, &StudyRow::error},
      {"elastic", "elastic.png", "force evaluations", "|E / E_2D - 1|",
       &StudyRow::force_evaluations, &StudyRow::young_error},
      {"lithostatic", "lithostatic.png", "force evaluations",
       "max |sigma_v / (rho_eff g z) - 1|", &StudyRow::force_evaluations,
       &StudyRow::sigma_v_error},
      {"coupled", "coupled_pressure.png", "wall time [s]", "pressure L2 difference vs reference",
       &StudyRow::wall_s, &StudyRow::pressure_l2},
      {"coupled", "coupled_cracks.png", "wall time [s]", "1 - Jaccard of broken springs",
       &StudyRow::wall_s, &StudyRow::error},
  };
  for (const Plot& pl : plots) {
    if (std::none_of(rows.begin(), rows.end(), [&](const StudyRow& r) { return r.group == pl.group; }))
      continue;
    std::map<std::string, io::XySeries> by_knob;
    std::vector<std::string> order;
    for (const auto& r : rows) {
      if (r.group != pl.group || r.knob == "reference") continue;
      if (!by_knob.count(r.knob)) order.push_back(r.knob), by_knob[r.knob].name = r.knob;
      by_knob[r.knob].x.push_back(r.*pl.x);
      by_knob[r.knob].y.push_back(r.*pl.y);
    }
    std::vector<io::XySeries> series;
    for (const auto& k : order) series.push_back(by_knob[k]);
    io::XyPlotOptions po;
    po.title = std::string("Trade-off: ") + pl.group + " (" + pl.ylabel + " vs cost)";
    po.xlabel = pl.xlabel;
    po.ylabel = pl.ylabel;
    io::render_xy_plot_png(dir / pl.file, series, po);
  }
  return md;
}

}  // namespace hf
