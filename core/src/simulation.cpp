#include "hydrofrac/core/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "hydrofrac/core/io/checkpoint.hpp"
#include "hydrofrac/core/scene/scene_io.hpp"
#include "hydrofrac/kernels/particle_state.hpp"

namespace hf {

namespace {

std::string fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, a);
  return buf;
}

bool in_band(real y, const Layer& l) { return y >= l.y_min && y <= l.y_max; }

// Buoyant density: rho_s - rho_f when the pores hold fluid.
real effective_density(const Scene& s) {
  return s.gravity.rho_s - (s.fluid.enabled ? s.fluid.rho_f : 0.0);
}

}  // namespace

MechanicsParams mechanics_params(const Scene& s, const Lattice& lattice) {
  MechanicsParams m;
  m.scheme = s.relaxation.scheme == RelaxationScheme::sor ? RelaxScheme::sor : RelaxScheme::cg;
  m.tolerance = s.relaxation.tolerance;
  m.max_iterations = static_cast<index_t>(s.relaxation.max_iterations);
  m.omega = s.relaxation.omega;
  m.step_cap = s.relaxation.step_cap;
  m.box_width = s.lattice.width;
  m.force_scale = spring_stiffness(s.lattice) * lattice_spacing(s.lattice);
  m.wall_stiffness = wall_stiffness(s.lattice);
  m.thickness = s.lattice.thickness;
  m.break_mode = s.breaking.mode == BreakingMode::single ? BreakMode::single : BreakMode::batch;
  // A servo wall's force is a sum over its ~nx contacts, each known only to the relaxation
  // tolerance (tolerance * k a): a relative mismatch of 1e-6 of a 7 MPa overburden is below
  // that noise, and the secant then never settles. 1e-3 (0.1 % of the stress) is reachable.
  m.servo_tolerance = std::max<real>(m.servo_tolerance, 1e-3);
  // Walls start touching the lattice's extents, so they do not preload it.
  const Extent e = lattice_extent(lattice.particles);
  const real pos[4] = {e.xmin, e.xmax, e.ymin, e.ymax};
  for (int side = 0; side < 4; ++side) {
    m.walls[side].active = true;
    m.walls[side].position = pos[side];
  }
  if (s.gravity.enabled) {
    m.gravity = s.gravity.g;
    m.solid_density = s.gravity.rho_s;
    m.fluid_density = s.fluid.enabled ? s.fluid.rho_f : 0.0;
    // The overburden of the rock above the box top: a servo top wall at -rho_eff g depth.
    if (s.lattice.depth > 0 && !(s.loading.mode == LoadingMode::servo && s.loading.stress_y != 0)) {
      auto& top = m.walls[static_cast<int>(WallSide::top)];
      top.servo = true;
      top.stress = -effective_density(s) * s.gravity.g * s.lattice.depth;
    }
  }
  if (s.loading.mode == LoadingMode::servo) {
    // Scene stresses are compressive magnitudes; mechanics is positive extensional.
    if (s.loading.stress_x != 0)
      for (auto side : {WallSide::left, WallSide::right}) {
        m.walls[static_cast<int>(side)].servo = true;
        m.walls[static_cast<int>(side)].stress = -s.loading.stress_x;
      }
    if (s.loading.stress_y != 0)
      for (auto side : {WallSide::bottom, WallSide::top}) {
        m.walls[static_cast<int>(side)].servo = true;
        m.walls[static_cast<int>(side)].stress = -s.loading.stress_y;
      }
  }
  return m;
}

Simulation::Simulation(const Scene& scene) : scene_(scene) {
  validate_scene(scene_);
  const auto& L = scene_.lattice;
  lattice_ = lattice_in_box(static_cast<index_t>(L.nx), L.width, L.height, spring_stiffness(L),
                            spring_strength(L), L.orientation);
  auto& p = lattice_.particles;
  auto& b = lattice_.bonds;
  box_margin_ = 3 * lattice_spacing(L);

  // Hydraulic radius: the scene's factor and the layers' (seals).
  for (index_t q = 0; q < p.size(); ++q) {
    p.fluid_radius[q] *= L.fluid_radius_factor;
    for (const Layer& l : scene_.layers)
      if (in_band(p.y[q], l)) p.fluid_radius[q] *= l.fluid_radius_factor;
  }
  // Per-particle Young's modulus (spread and layers): a spring takes the mean of its ends.
  bool varied_e = L.young_modulus_spread > 0;
  for (const Layer& l : scene_.layers) varied_e |= l.young_modulus_factor != 1;
  if (varied_e) {
    std::vector<real> ef(static_cast<std::size_t>(p.size()), 1.0);
    StrengthRng erng(static_cast<std::uint64_t>(L.seed) ^ 0x9e3779b97f4a7c15ull);
    for (index_t q = 0; q < p.size(); ++q) {
      if (L.young_modulus_spread > 0)
        ef[q] = 1 + erng.uniform(-L.young_modulus_spread, L.young_modulus_spread);
      for (const Layer& l : scene_.layers)
        if (in_band(p.y[q], l)) ef[q] *= l.young_modulus_factor;
    }
    for (index_t e = 0; e < b.size(); ++e) b.k[e] *= 0.5 * (ef[b.i[e]] + ef[b.j[e]]);
  }
  if (scene_.loading.flush_sides) flush_side_contacts();
  if (scene_.loading.confining_stress > 0) apply_confinement();
  build_mechanics();
  if (scene_.fluid.enabled) build_fluid();
}

// The staggered rows alternately start at x = a/4 and 3a/4 (and end a/2 apart on the right),
// so a flat side wall at the lattice's extent touches only every other row: the edge
// particles in between have no lateral support, and a compressing wall squeezes them out of
// the edge column (springs there break in tension long before the bulk). Give each row's
// edge particle that falls short a wall-contact radius reaching the extent, so that every
// row touches the side walls. Only the mechanical radius changes (walls, the stress's contact
// arm); the fluid radius, the springs and the rest lengths stay. The top and bottom rows are
// left as they are: a larger radius there would also reach past the top/bottom wall.
// In the columns lattice the sides are straight and the staggered edges are the bottom and
// top (odd columns start a/2 higher, even ones end a/2 lower): there each column's end
// particle that falls short reaches the bottom and top walls instead, the first and last
// columns left as they are.
void Simulation::flush_side_contacts() {
  auto& p = lattice_.particles;
  const index_t nx = lattice_.spec.nx, ny = lattice_.spec.ny;
  const Extent e = lattice_extent(p);
  const real eps = 1e-9 * lattice_.spec.spacing;
  if (lattice_.spec.orientation == LatticeOrientation::columns) {
    for (index_t i = 1; i + 1 < nx; ++i) {
      const index_t first = i, last = (ny - 1) * nx + i;
      const real short_bottom = (p.y[first] - p.radius[first]) - e.ymin;
      if (short_bottom > eps) p.radius[first] += short_bottom;
      const real short_top = e.ymax - (p.y[last] + p.radius[last]);
      if (short_top > eps) p.radius[last] += short_top;
    }
    return;
  }
  for (index_t j = 1; j + 1 < ny; ++j) {
    const index_t first = j * nx, last = j * nx + nx - 1;
    const real short_left = (p.x[first] - p.radius[first]) - e.xmin;
    if (short_left > eps) p.radius[first] += short_left;
    const real short_right = e.xmax - (p.x[last] + p.radius[last]);
    if (short_right > eps) p.radius[last] += short_right;
  }
}

// An isotropic biaxial strain -eps0 of the central-spring lattice carries the stress
// -E_2D eps0 / (1 - nu_2D) in both directions (E_2D = E, nu_2D = 1/3): shrinking every
// position about the box centre by eps0 = (2/3) sigma / E gives the scene's confinement at
// once, and the walls (placed at the lattice's extent by mechanics_params) then hold it. The
// first relaxation only settles the edge particles into the walls' penalty overlap. The
// previous positions move with the current ones, so no solid velocity is seen.
void Simulation::apply_confinement() {
  auto& p = lattice_.particles;
  const auto& L = scene_.lattice;
  const real eps0 = (2.0 / 3.0) * scene_.loading.confining_stress / L.young_modulus;
  const Extent e = lattice_extent(p);
  const real cx = 0.5 * (e.xmin + e.xmax), cy = 0.5 * (e.ymin + e.ymax);
  for (index_t q = 0; q < p.size(); ++q) {
    p.x[q] = cx + (1 - eps0) * (p.x[q] - cx);
    p.y[q] = cy + (1 - eps0) * (p.y[q] - cy);
    p.x_prev[q] = p.x[q];
    p.y_prev[q] = p.y[q];
  }
}

// The walls are penalty springs: to carry sigma each edge particle must overlap its wall by
// f / k_w, f = sigma times the particle's share of the wall (a along the bottom and top
// rows, the row spacing sqrt(3)/2 a at the sides, twice that when only every other row
// touches). A wall at the shrunk extent would let the lattice expand by that much, 3/nx of
// eps0 (3 % of the confinement at nx = 100): the walls start that much further in.
void Simulation::confine_walls() {
  const auto& L = scene_.lattice;
  const real sigma = scene_.loading.confining_stress, a = lattice_spacing(L);
  const real k_w = mechanics_->wall_stiffness();
  const real side_share = (scene_.loading.flush_sides ? 0.5 : 1.0) * std::sqrt(3.0) * a;
  for (int side = 0; side < 4; ++side) {
    WallSpec w = mechanics_->wall(static_cast<WallSide>(side));
    const real overlap = sigma * (side < 2 ? side_share : a) * L.thickness / k_w;
    w.position += (side == 0 || side == 2) ? overlap : -overlap;
    mechanics_->set_wall(static_cast<WallSide>(side), w);
  }
}

void Simulation::build_mechanics() {
  const auto& L = scene_.lattice;
  mechanics_ = std::make_unique<Mechanics>(lattice_.particles, lattice_.bonds,
                                           mechanics_params(scene_, lattice_));
  if (scene_.breaking.enabled) {
    StrengthDisorder d;
    d.mean = spring_strength(L);
    d.seed = static_cast<std::uint64_t>(L.seed);
    switch (L.disorder) {
      case DisorderKind::none:
        d.distribution = StrengthDistribution::uniform;
        d.delta = 0;
        break;
      case DisorderKind::uniform:
        d.distribution = StrengthDistribution::uniform;
        d.delta = L.disorder_spread;
        break;
      case DisorderKind::normal:
        d.distribution = StrengthDistribution::normal;
        d.sigma = L.disorder_sigma * d.mean;
        break;
    }
    mechanics_->rng() = StrengthRng(d.seed);
    mechanics_->assign_strengths(d);
    auto& p = lattice_.particles;
    auto& b = lattice_.bonds;
    for (const Layer& l : scene_.layers)
      if (l.strength_factor != 1)
        for (index_t e = 0; e < b.size(); ++e)
          if (in_band(p.y[b.i[e]], l) && in_band(p.y[b.j[e]], l)) b.strength[e] *= l.strength_factor;
  } else {
    for (auto& s : lattice_.bonds.strength) s = std::numeric_limits<float>::infinity();
  }
  if (scene_.loading.confining_stress > 0) confine_walls();
  const real rate = scene_.loading.strain_rate;
  switch (scene_.loading.mode) {
    case LoadingMode::extension: mechanics_->set_extension(rate); break;
    case LoadingMode::compression: mechanics_->set_compression(rate); break;
    case LoadingMode::pure_shear: mechanics_->set_pure_shear(rate); break;
    case LoadingMode::uniaxial: mechanics_->set_uniaxial(rate); break;
    case LoadingMode::velocity: {
      const real v[4] = {scene_.loading.velocity_left, scene_.loading.velocity_right,
                         scene_.loading.velocity_bottom, scene_.loading.velocity_top};
      for (int side = 0; side < 4; ++side) {
        WallSpec w = mechanics_->wall(static_cast<WallSide>(side));
        // Scene velocities are positive outward; mechanics' positive towards +x / +y.
        w.velocity = (side % 2 == 0) ? -v[side] : v[side];
        mechanics_->set_wall(static_cast<WallSide>(side), w);
      }
      break;
    }
    case LoadingMode::none:
    case LoadingMode::servo: break;
  }
}

void Simulation::build_fluid() {
  const auto& L = scene_.lattice;
  const auto& F = scene_.fluid;
  grid_ = build_grid(L.width, L.height, lattice_spacing(L), F.grid_ratio);
  DepositParams<real> dp;
  dp.area_factor = F.area_factor;
  dp.grain_diameter = F.grain_diameter;
  dp.cutoff = F.solid_fraction_cutoff;
  coupling_ = std::make_unique<GridCoupling>(lattice_.particles.size(), *grid_, dp);
  bool perm_layers = false;
  for (const Layer& l : scene_.layers) perm_layers |= l.permeability_factor != 1;
  if (perm_layers) {
    std::vector<real> f(static_cast<std::size_t>(grid_->size()), 1.0);
    for (index_t j = 0; j < grid_->ny(); ++j)
      for (index_t i = 0; i < grid_->nx(); ++i)
        for (const Layer& l : scene_.layers)
          if (in_band(grid_->y0() + j * grid_->spacing(), l))
            f[grid_->node(i, j)] *= l.permeability_factor;
    coupling_->set_permeability_factor(std::move(f));
  }
  FluidParams fp;
  fp.mu = F.mu;
  fp.beta = F.beta;
  fp.rho_f = F.rho_f;
  fp.grain_diameter = F.grain_diameter;
  auto side = [](const BoundarySide& s) {
    return s.type == BoundaryType::dirichlet ? SideBC::dirichlet(s.value, s.ramp_rate)
                                             : SideBC::no_flow();
  };
  BoundaryConditions bc;
  bc.west = side(F.left);
  bc.east = side(F.right);
  bc.south = side(F.bottom);
  bc.north = side(F.top);
  Sources src;
  for (const Source& s : scene_.sources) {
    if (s.kind == SourceKind::pressure_rate) {
      PressureSource ps;
      ps.x = s.x, ps.y = s.y, ps.radius = s.radius, ps.rate = s.rate, ps.p0 = 0, ps.cap = s.max;
      src.held.push_back(ps);
    } else {
      VolumeSource vs;
      vs.x = s.x, vs.y = s.y, vs.radius = s.radius, vs.volume_rate = s.rate;
      src.injection.push_back(vs);
    }
  }
  PressureSolverOptions opt;
  switch (F.integrator) {
    case PressureIntegrator::peaceman_rachford: opt.scheme = AdiScheme::peaceman_rachford; break;
    case PressureIntegrator::backward_euler: opt.scheme = AdiScheme::backward_euler; break;
    case PressureIntegrator::rannacher: opt.scheme = AdiScheme::rannacher; break;
  }
  opt.op = F.op == PressureOperator::conservative ? DiffusionOperator::conservative
                                                  : DiffusionOperator::node_k;
  opt.substeps = static_cast<int>(F.substeps);
  opt.rannacher_steps = static_cast<int>(F.rannacher_steps);
  solver_ = std::make_unique<PressureSolver>(fp, bc, src, opt);
  for (auto& v : grid_->P) v = F.initial_pressure;
  coupling_->deposit(Threads{}, lattice_.particles, *grid_, 0.0);
}

// Coefficients at the middle of the coming step from the last two deposits: porosity
// linearly (1.5 phi^n - 0.5 phi^(n-1), kept in (0, 1)), permeability log-linearly
// (K^n sqrt(K^n / K^(n-1)), which stays positive). The first step has no history: lagged.
void Simulation::extrapolate_coefficients() {
  auto& g = *grid_;
  if (prev_porosity_.empty()) {
    prev_porosity_ = g.porosity;
    prev_permeability_ = g.permeability;
    return;
  }
  for (index_t o = 0; o < g.size(); ++o) {
    const real phi = g.porosity[o], K = g.permeability[o];
    const real phi_e = 1.5 * phi - 0.5 * prev_porosity_[o];
    const real K_e = K * std::sqrt(K / prev_permeability_[o]);
    prev_porosity_[o] = phi, prev_permeability_[o] = K;
    g.porosity[o] = std::clamp(phi_e, 0.5 * phi, 0.5 * (1 + phi));
    g.permeability[o] = std::isfinite(K_e) ? K_e : K;
  }
}

void Simulation::settle() {
  if (settled_) return;
  settled_ = true;
  if (!scene_.gravity.enabled || !scene_.relaxation.enabled) return;
  for (std::int64_t k = 0; k < std::max<std::int64_t>(1, scene_.gravity.settle_steps); ++k) {
    const BreakReport br = scene_.breaking.enabled ? mechanics_->break_and_relax(0) : BreakReport{};
    if (!scene_.breaking.enabled) {
      const RelaxReport r = mechanics_->relax();
      if (!r.converged)
        throw SimulationError("gravity settling: relaxation did not converge (residual " +
                              fmt("%.3g", r.residual) + ")");
    } else if (!br.converged) {
      throw SimulationError("gravity settling: relaxation did not converge (residual " +
                            fmt("%.3g", br.last.residual) + ")");
    }
    for (const BreakEvent& e : br.events) events_.push_back({e, 0.0});
    broken_total_ += static_cast<index_t>(br.events.size());
  }
  // Settling displacements are not solid velocities of the first step.
  save_positions(Threads{}, lattice_.particles.view());
}

StepRecord Simulation::step() {
  settle();
  const auto t0 = std::chrono::steady_clock::now();
  const real dt = scene_.time.dt;
  auto& p = lattice_.particles;

  mechanics_->advance_walls(dt);  // 1. loading
  if (grid_) {
    coupling_->deposit(Threads{}, p, *grid_, step_ > 0 ? dt : 0.0);  // 2. particles -> grid
    if (scene_.fluid.coefficients == CoefficientUpdate::extrapolated) extrapolate_coefficients();
  }
  save_positions(Threads{}, p.view());
  if (grid_) {
    if (last_step_events_ > 0) solver_->notify_jump();  // a fracture opened: restart-up
    solver_->step(grid_->view(), dt, time_);            // 3. pressure
    coupling_->seepage(Threads{}, p, *grid_);           // 4. grid -> particles
  }
  BreakReport br;  // 5. relax and break
  index_t iters = 0, evals = 0;
  if (scene_.relaxation.enabled) {
    if (scene_.breaking.enabled) {
      br = mechanics_->break_and_relax(static_cast<index_t>(step_ + 1));
      iters = br.iterations, evals = br.force_evaluations;
    } else {
      br.last = mechanics_->relax();
      br.converged = br.last.converged;
      iters = br.last.iterations, evals = br.last.force_evaluations;
    }
    if (!br.converged) {
      // In the unstable regime of the staggered coupling the pressure surge can tear the
      // lattice apart before the pressure check sees it: name that cause too.
      const real tau = grid_ ? coupling_strength() : 0;
      const std::string at = "step " + std::to_string(step_ + 1) + ": ";
      const std::string res = "residual max|F|/(k a) = " + fmt("%.3g", br.last.residual) +
                              ", tolerance " + fmt("%.3g", scene_.relaxation.tolerance);
      if (br.last.servo_iterations > 0 && br.last.residual <= scene_.relaxation.tolerance) {
        // Every relaxation converged, but the servo walls found no position that carries
        // their stress: the lattice is not held between the walls any more.
        throw SimulationError(at + "the servo walls did not settle within " +
                              std::to_string(mechanics_->params().servo_max_iterations) +
                              " servo iterations (the relaxations converged, " + res + ")" +
                              jacking_note());
      }
      throw SimulationError(at + "relaxation did not converge within " +
                            std::to_string(scene_.relaxation.max_iterations) + " iterations (" +
                            res + ")" +
                            (tau > 1 ? "; the scene is unstable: " + coupling_instability_note()
                                     : std::string()));
    }
  }
  ++step_;
  time_ += dt;
  last_step_events_ = br.events.size();
  for (const BreakEvent& e : br.events) events_.push_back({e, time_});
  broken_total_ += static_cast<index_t>(br.events.size());
  breaks_per_step_.push_back(static_cast<index_t>(br.events.size()));
  check_state();
  StepRecord rec = diagnostics(br, iters, evals);
  rec.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rec;
}

StepRecord Simulation::diagnostics(const BreakReport& br, index_t iters, index_t evals) {
  StepRecord r;
  r.step = step_;
  r.time = time_;
  r.new_breaks = static_cast<index_t>(br.events.size());
  r.broken_total = broken_total_;
  r.relax_iterations = iters;
  r.force_evaluations = evals;
  r.relax_residual = br.last.residual;
  r.relax_displacement = br.last.last_displacement;
  r.relax_converged = br.converged;
  const StressMeans<real> sums = mechanics_->stress_sums();
  const auto& p = lattice_.particles;
  real fx = 0, fy = 0;
  for (index_t q = 0; q < p.size(); ++q) fx += p.fext_x[q], fy += p.fext_y[q];
  r.mean_stress = sums.mean / p.size();
  r.differential_stress = sums.differential / p.size();
  r.seepage_fx = fx;
  r.seepage_fy = fy;
  if (solver_ && !solver_->sources().held.empty())
    r.source_pressure = solver_->sources().held.front().at(time_);
  return r;
}

void Simulation::displacements(std::vector<real>& ux, std::vector<real>& uy) const {
  const auto& p = lattice_.particles;
  ux.resize(static_cast<std::size_t>(p.size()));
  uy.resize(static_cast<std::size_t>(p.size()));
  for (index_t q = 0; q < p.size(); ++q) {
    const LatticePosition r = reference_position(lattice_.spec, q);
    ux[q] = p.x[q] - r.x;
    uy[q] = p.y[q] - r.y;
  }
}

StressField Simulation::stress() const {
  StressField s;
  mechanics_->compute_stress(s);
  return s;
}

std::pair<real, real> Simulation::source_position() const {
  if (!scene_.sources.empty()) return {scene_.sources.front().x, scene_.sources.front().y};
  return {0.5 * scene_.lattice.width, 0.5 * scene_.lattice.height};
}

real Simulation::imposed_pressure_scale() const {
  real scale = scene_.lattice.tensile_strength;
  scale = std::max(scale, std::abs(scene_.fluid.initial_pressure));
  if (!solver_) return scale;
  for (const PressureSource& s : solver_->sources().held) scale = std::max(scale, std::abs(s.at(time_)));
  const BoundaryConditions& bc = solver_->boundary_conditions();
  for (const SideBC* side : {&bc.west, &bc.east, &bc.south, &bc.north})
    if (side->kind == SideBC::Kind::dirichlet) scale = std::max(scale, std::abs(side->at(time_)));
  // Injection: all fluid injected so far stored in the smallest, least porous node bounds P.
  if (solver_->injection_rate() != 0) {
    const auto& g = *grid_;
    const real phi_min = *std::min_element(g.porosity.begin(), g.porosity.end());
    const real area_min = 0.25 * g.spacing() * g.spacing();
    scale += std::abs(solver_->injection_rate()) * time_ / (phi_min * scene_.fluid.beta * area_min);
  }
  return scale;
}

real Simulation::coupling_strength() const {
  if (!grid_) return 0;
  const auto& g = *grid_;
  real phi = 0;
  for (real v : g.porosity) phi += v;
  phi /= static_cast<real>(g.size());
  const real bulk = 0.75 * scene_.lattice.young_modulus;  // drained 2D lattice: sqrt(3)/2 k / l
  return 1 / (phi * scene_.fluid.beta * bulk);
}

std::string Simulation::coupling_instability_note() const {
  return "the explicit coupling of the undrained source term -(1+beta P) div u_s "
         "is unstable when 1/(phi beta) is large against the lattice's drained bulk "
         "modulus (here 1/(phi beta K) = " + fmt("%.3g", coupling_strength()) +
         "; the staggered step is stable below about 1, and a broken lattice has K -> 0). "
         "Use a higher porosity, a more compressible fluid or a stiffer rock";
}

// Hydraulic jacking: the pore pressure pushes the lattice apart harder than the servo walls
// may push back, so no wall position carries their stress.
// - Under gravity with an overburden (servo top wall), the upward seepage force summed over
//   the lattice equals the integral of P over the bottom face (P = 0 on top). Once it
//   exceeds the buoyant weight of the box plus the overburden, the pore pressure lifts the
//   whole box off its base.
// - Between an opposing pair of servo walls (a remote stress on both sides), the seepage
//   forces on the parts on either side of a cut push them apart by the integral of P over
//   the cut. Once that reaches the walls' force, a cut that is broken through opens.
std::string Simulation::jacking_note() const {
  if (!grid_) return {};
  const auto& p = lattice_.particles;
  const index_t n = p.size();
  if (scene_.gravity.enabled && mechanics_->wall(WallSide::top).servo &&
      !mechanics_->wall(WallSide::bottom).servo) {
    real up = 0;
    for (index_t q = 0; q < n; ++q) up += p.fext_y[q];
    const real weight = -mechanics_->body_force().fy * static_cast<real>(n);
    const real overburden = mechanics_->servo_target(WallSide::top);
    if (up < 0.98 * (weight + overburden)) return {};
    return "; the pore pressure lifts the whole box (hydraulic jacking): the upward seepage "
           "force " + fmt("%.4g", up) + " N/m (the integral of P over the bottom) has reached "
           "the buoyant weight plus the overburden, " + fmt("%.4g", weight + overburden) +
           " N/m, i.e. the mean pore pressure on the base is at the lithostatic stress there. "
           "Cap the source lower, or keep its pressure local (lower permeability)";
  }
  for (int axis = 0; axis < 2; ++axis) {
    const auto lo = static_cast<WallSide>(2 * axis), hi = static_cast<WallSide>(2 * axis + 1);
    if (!mechanics_->wall(lo).servo || !mechanics_->wall(hi).servo) continue;
    const std::vector<real>& c = axis == 0 ? p.x : p.y;
    const std::vector<real>& f = axis == 0 ? p.fext_x : p.fext_y;
    std::vector<index_t> order(static_cast<std::size_t>(n));
    for (index_t q = 0; q < n; ++q) order[q] = q;
    std::sort(order.begin(), order.end(), [&](index_t a, index_t b) { return c[a] < c[b]; });
    real total = 0;
    for (index_t q = 0; q < n; ++q) total += f[q];
    // Over every cut between consecutive particles: the mean outward push on the two parts.
    real below = 0, push = 0, at = 0;
    for (index_t k = 0; k + 1 < n; ++k) {
      below += f[order[k]];
      const real apart = 0.5 * ((total - below) - below);
      if (apart > push) push = apart, at = 0.5 * (c[order[k]] + c[order[k + 1]]);
    }
    const real hold = 0.5 * (mechanics_->servo_target(lo) + mechanics_->servo_target(hi));
    if (push < 0.98 * hold) continue;
    return std::string("; the pore pressure pushes the box apart (hydraulic jacking): across ") +
           (axis == 0 ? "x = " : "y = ") + fmt("%.4g", at) + " m the seepage forces push the two "
           "sides apart by " + fmt("%.4g", push) + " N/m (the integral of P over that cut), "
           "which has reached the servo walls' " + fmt("%.4g", hold) + " N/m: the pore "
           "pressure there exceeds the remote stress, and a crack through that cut opens without "
           "bound. Cap the source below the remote stress, or end the run before this step";
  }
  return {};
}

void Simulation::check_state() const {
  const std::string at = " at step " + std::to_string(step_);
  if (grid_) {
    const auto& g = *grid_;
    auto node = [&](index_t o) {
      return "grid node (" + std::to_string(o % g.nx()) + ", " + std::to_string(o / g.nx()) + ")";
    };
    const real scale = imposed_pressure_scale();
    for (index_t o = 0; o < g.size(); ++o) {
      if (!std::isfinite(g.P[o]))
        throw SimulationError("pore pressure P is not finite at " + node(o) + at);
      if (!std::isfinite(g.permeability[o]) || !std::isfinite(g.porosity[o]))
        throw SimulationError("porosity/permeability not finite at " + node(o) + at);
      if (std::abs(g.P[o]) > 10 * scale)
        throw SimulationError(
            "pore pressure P = " + fmt("%.3g", g.P[o]) + " Pa at " + node(o) + at +
            " is more than 10x the largest imposed pressure or strength (" + fmt("%.3g", scale) +
            " Pa): " + coupling_instability_note());
    }
  }
  const auto& p = lattice_.particles;
  const Walls w = mechanics_->walls();
  const real xlo = std::min<real>(0, w.left) - box_margin_;
  const real xhi = std::max<real>(scene_.lattice.width, w.right) + box_margin_;
  const real ylo = std::min<real>(0, w.bottom) - box_margin_;
  const real yhi = std::max<real>(scene_.lattice.height, w.top) + box_margin_;
  for (index_t q = 0; q < p.size(); ++q) {
    if (!std::isfinite(p.x[q]) || !std::isfinite(p.y[q]))
      throw SimulationError("particle position is not finite (particle " + std::to_string(q) +
                            ")" + at);
    if (p.x[q] < xlo || p.x[q] > xhi || p.y[q] < ylo || p.y[q] > yhi)
      throw SimulationError("particle " + std::to_string(q) + " left the box (x = " +
                            fmt("%.6g", p.x[q]) + " m, y = " + fmt("%.6g", p.y[q]) + " m)" + at);
  }
}

}  // namespace hf
