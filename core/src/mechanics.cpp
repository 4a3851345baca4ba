#include "hydrofrac/core/mechanics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "hydrofrac/exec/exec.hpp"
#include "hydrofrac/kernels/lattice_forces.hpp"
#include "hydrofrac/kernels/lattice_stencil.hpp"
#include "hydrofrac/kernels/relax.hpp"

namespace hf {

namespace {

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("mechanics parameter ") + what);
}

bool finite(real v) { return std::isfinite(v); }

}  // namespace

const char* to_string(RelaxScheme s) { return s == RelaxScheme::sor ? "sor" : "cg"; }
const char* to_string(BreakMode m) { return m == BreakMode::single ? "single" : "batch"; }

void validate(const MechanicsParams& m) {
  require(m.tolerance > 0 && finite(m.tolerance), "'tolerance' must be > 0");
  require(m.max_iterations > 0, "'max_iterations' must be > 0");
  require(m.omega > 0 && m.omega < 2, "'omega' must lie in (0, 2)");
  require(m.step_cap > 0 && finite(m.step_cap), "'step_cap' must be > 0");
  require(m.displacement_tolerance > 0, "'displacement_tolerance' must be > 0");
  require(m.check_interval >= 1, "'check_interval' must be >= 1");
  require(m.force_scale >= 0 && finite(m.force_scale), "'force_scale' must be >= 0 (0 = k a)");
  require(m.box_width >= 0 && finite(m.box_width), "'box_width' must be >= 0");
  require(m.wall_stiffness >= 0 && finite(m.wall_stiffness),
          "'wall_stiffness' must be >= 0 (0 = spring stiffness); negative stiffness refused");
  require(m.gravity >= 0 && finite(m.gravity), "'gravity' must be >= 0");
  require(m.solid_density >= 0 && finite(m.solid_density), "'solid_density' must be >= 0");
  require(m.fluid_density >= 0 && finite(m.fluid_density), "'fluid_density' must be >= 0");
  require(m.gravity == 0 || m.solid_density >= m.fluid_density,
          "'solid_density' must be >= 'fluid_density' (buoyant rock would float)");
  require(m.particle_area >= 0 && finite(m.particle_area), "'particle_area' must be >= 0");
  require(m.thickness > 0 && finite(m.thickness), "'thickness' must be > 0");
  require(m.max_breaks_per_call >= 1, "'max_breaks_per_call' must be >= 1");
  require(m.servo_tolerance > 0, "'servo_tolerance' must be > 0");
  require(m.servo_max_iterations >= 1, "'servo_max_iterations' must be >= 1");
  require(m.min_parallel >= 0, "'min_parallel' must be >= 0");
  for (const WallSpec& w : m.walls) {
    require(finite(w.position) && finite(w.velocity), "wall 'position'/'velocity' must be finite");
    require(!w.servo || (w.active && w.stress <= 0 && finite(w.stress)),
            "servo wall 'stress' must be <= 0 (compressive; walls only push) on an active wall");
  }
}

StressView StressField::view() {
  return {sxx.data(), syy.data(), sxy.data(), static_cast<index_t>(sxx.size())};
}

Mechanics::Mechanics(ParticleStore& particles, BondStore& bonds, const MechanicsParams& params)
    : p_(&particles), b_(&bonds) {
  validate(params);
  const index_t n = particles.size();
  if (bonds.incidence().n != n)
    throw std::invalid_argument("Mechanics: call bonds.build_incidence(n_particles) first");
  const LatticeStencil st = bonds.incidence().lattice;
  if (st.nx > 0 && !stencil_matches(st, bonds.i.data(), bonds.j.data(), bonds.size(), n))
    throw std::invalid_argument("Mechanics: bonds changed since bonds.build_incidence()");
  real kmax = 0, rest_sum = 0;
  for (index_t e = 0; e < bonds.size(); ++e) {
    if (!(bonds.k[e] > 0) || !finite(bonds.k[e]))
      throw std::invalid_argument("Mechanics: bond stiffness k must be positive (bond " +
                                  std::to_string(e) + ")");
    if (!(bonds.rest[e] > 0))
      throw std::invalid_argument("Mechanics: bond rest length must be positive");
    if (!(bonds.strength[e] > 0))
      throw std::invalid_argument("Mechanics: bond strength must be positive");
    kmax = std::max(kmax, bonds.k[e]);
    rest_sum += bonds.rest[e];
  }
  for (index_t q = 0; q < n; ++q)
    if (!(particles.radius[q] > 0))
      throw std::invalid_argument("Mechanics: particle radius must be positive");
  if (n == 0) throw std::invalid_argument("Mechanics: the lattice has no particles");
  mean_rest_ = bonds.size() > 0 ? rest_sum / bonds.size() : 2 * particles.radius[0];
  if (kmax == 0) kmax = 1;
  kmax_ = kmax;
  zx_.assign(n, 0);
  zy_.assign(n, 0);
  dx_.assign(n, 0);
  dy_.assign(n, 0);
  bond_scratch_.assign(static_cast<std::size_t>(bonds.size()), 0);
  set_params(params);
}

void Mechanics::set_params(const MechanicsParams& params) {
  validate(params);
  params_ = params;
  force_scale_ = params.force_scale > 0 ? params.force_scale : kmax_ * mean_rest_;
  wall_k_ = params.wall_stiffness > 0 ? params.wall_stiffness : kmax_;
  area_ = params.particle_area > 0 ? params.particle_area : 0.86602540378443864676 * mean_rest_ * mean_rest_;
  if (params.box_width > 0) {
    box_width_ = params.box_width;
  } else if (p_->size() > 0) {
    const auto [lo, hi] = std::minmax_element(p_->x.begin(), p_->x.end());
    box_width_ = (*hi - *lo) + 2 * p_->radius[0];
  } else {
    box_width_ = 1;
  }
  if (params.pure_shear) {
    const auto& w = params_.walls;
    box_area_ = (w[1].position - w[0].position) * (w[3].position - w[2].position);
  }
}

Walls Mechanics::walls() const {
  Walls w;
  const auto& s = params_.walls;
  w.left = s[0].position;
  w.right = s[1].position;
  w.bottom = s[2].position;
  w.top = s[3].position;
  w.k = wall_k_;
  w.active = (s[0].active ? wall_left : 0u) | (s[1].active ? wall_right : 0u) |
             (s[2].active ? wall_bottom : 0u) | (s[3].active ? wall_top : 0u);
  return w;
}

BodyForce Mechanics::body_force() const {
  const real rho_eff = params_.solid_density - params_.fluid_density;
  return {0.0, -rho_eff * params_.gravity * area_ * params_.thickness};
}

void Mechanics::set_wall(WallSide side, const WallSpec& w) {
  MechanicsParams m = params_;
  m.walls[static_cast<int>(side)] = w;
  set_params(m);
}

void Mechanics::place_wall_at_extent(WallSide side) {
  const int s = static_cast<int>(side);
  real lo = std::numeric_limits<real>::max(), hi = std::numeric_limits<real>::lowest();
  for (index_t q = 0; q < p_->size(); ++q) {
    const real c = s < 2 ? p_->x[q] : p_->y[q];
    lo = std::min(lo, c - p_->radius[q]);
    hi = std::max(hi, c + p_->radius[q]);
  }
  WallSpec w = params_.walls[s];
  w.active = true;
  w.position = (s == 0 || s == 2) ? lo : hi;
  set_wall(side, w);
}

void Mechanics::set_extension(real rate) {
  auto& w = params_.walls;
  const real half = 0.5 * rate * (w[1].position - w[0].position);
  w[0].velocity = -half;
  w[1].velocity = +half;
  w[2].velocity = w[3].velocity = 0;
  params_.pure_shear = false;
}

void Mechanics::set_compression(real rate) { set_extension(-rate); }

void Mechanics::set_pure_shear(real rate) {
  set_extension(rate);
  auto& w = params_.walls;
  params_.pure_shear = true;
  box_area_ = (w[1].position - w[0].position) * (w[3].position - w[2].position);
}

void Mechanics::set_uniaxial(real rate) {
  auto& w = params_.walls;
  const real half = 0.5 * rate * (w[3].position - w[2].position);
  w[0].velocity = w[1].velocity = 0;
  w[2].velocity = +half;
  w[3].velocity = -half;
  params_.pure_shear = false;
}

void Mechanics::advance_walls(real dt) {
  auto& w = params_.walls;
  for (int s = 0; s < 4; ++s)
    if (!w[s].servo) w[s].position += w[s].velocity * dt;
  if (params_.pure_shear && !w[2].servo && !w[3].servo) {
    const real width = w[1].position - w[0].position;
    const real cy = 0.5 * (w[2].position + w[3].position);
    const real h = box_area_ / width;
    const real hb = cy - 0.5 * h, ht = cy + 0.5 * h;
    if (dt > 0) {
      w[2].velocity = (hb - (w[2].position - w[2].velocity * dt)) / dt;
      w[3].velocity = (ht - (w[3].position - w[3].velocity * dt)) / dt;
    }
    w[2].position = hb;
    w[3].position = ht;
  }
  time_ += dt;
}

void Mechanics::assign_strengths(const StrengthDisorder& d) {
  validate(d);
  rng_ = StrengthRng(d.seed);
  hf::assign_strengths(*b_, d, rng_);
}

real Mechanics::compute_forces() {
  return net_forces(space(), p_->view(), b_->view(), b_->incidence(), walls(), body_force(),
                    relax_scratch()) /
         force_scale_;
}

RelaxReport Mechanics::relax() { return relax(params_.scheme); }

RelaxReport Mechanics::relax(RelaxScheme scheme) {
  auto& w = params_.walls;
  // The servo loops: a lone servo wall controls its own force. Two opposing servo walls
  // (left + right, bottom + top) are one loop that controls their gap by the mean of their
  // two forces: the lattice between them is free to shift, so any net body or seepage force
  // along the axis must be carried as a difference of the two wall forces, and asking each
  // wall for its own stress would have no solution (the walls would chase the block).
  struct Loop {
    int a = -1, b = -1;  // wall sides (b = -1: a lone wall)
    bool has_prev = false;
    real prev_u = 0, prev_mis = 0;  // outward displacement and mismatch of the last update
    // The bracket: the mismatch falls as u grows, so the solution lies outward of the last
    // u that pushed too hard (lo) and inward of the last that pushed too softly (hi).
    bool has_lo = false, has_hi = false;
    real lo = 0, hi = 0;
    real width1 = 0, width2 = 0;  // the bracket's width one and two updates ago (0: none)
    real start_u = 0;  // u at this relax call's first update (set with has_prev)
  };
  std::array<Loop, 4> loops{};
  int nloops = 0;
  for (int axis = 0; axis < 2; ++axis) {
    const int lo = 2 * axis, hi = lo + 1;
    if (w[lo].servo && w[hi].servo) loops[nloops++] = {lo, hi};
    else if (w[lo].servo) loops[nloops++] = {lo};
    else if (w[hi].servo) loops[nloops++] = {hi};
  }
  if (nloops == 0) return relax_once(scheme);

  const auto outward = [](int s) { return (s == 0 || s == 2) ? -1.0 : 1.0; };
  const auto contacts = [&](int s) {
    index_t n = 0;
    Walls one = walls();
    one.active = 1u << s;
    for (index_t q = 0; q < p_->size(); ++q) {
      real fx = 0, fy = 0, kx = 0, ky = 0;
      add_wall_force(one, p_->x[q], p_->y[q], p_->radius[q], fx, fy, kx, ky);
      n += (kx + ky) > 0;
    }
    return n;
  };
  const auto touch = [&](int s) {  // move a wall that touches nothing onto the nearest disc
    real gap = std::numeric_limits<real>::max();
    for (index_t q = 0; q < p_->size(); ++q) {
      const real c = (s < 2) ? p_->x[q] : p_->y[q];
      gap = std::min(gap, (outward(s) > 0) ? w[s].position - (c + p_->radius[q])
                                           : (c - p_->radius[q]) - w[s].position);
    }
    const real move = -(gap + 1e-3 * mean_rest_) * outward(s);  // inward
    const real cap = 0.5 * mean_rest_;
    w[s].position += std::clamp(move, -cap, cap);
  };

  RelaxReport total;
  for (index_t it = 0; it < params_.servo_max_iterations; ++it) {
    RelaxReport r = relax_once(scheme);
    const index_t iters = total.iterations + r.iterations;
    const index_t evals = total.force_evaluations + r.force_evaluations;
    const real r0 = it == 0 ? r.initial_residual : total.initial_residual;
    total = r;
    total.iterations = iters;
    total.force_evaluations = evals;
    total.initial_residual = r0;
    total.servo_iterations = it + 1;
    if (!r.converged) return total;
    bool ok = true;
    for (int l = 0; l < nloops; ++l) {
      Loop& L = loops[l];
      const int n = L.b < 0 ? 1 : 2;
      const int side[2] = {L.a, L.b};
      real f[2] = {0, 0}, mis = 0, target = 0;
      for (int k = 0; k < n; ++k) {
        const auto ws = static_cast<WallSide>(side[k]);
        const real t = servo_target(ws);  // inward push [N/m]
        f[k] = wall_force(ws);
        mis += (f[k] - t) / n;  // > 0: pushes too hard, move outward
        target += t / n;
      }
      if (std::fabs(mis) <= params_.servo_tolerance * std::max(target, force_scale_ * 1e-12)) continue;
      ok = false;
      if (f[0] == 0 || (n == 2 && f[1] == 0)) {
        for (int k = 0; k < n; ++k)
          if (f[k] == 0) touch(side[k]);
        continue;  // no secant history across a contact change
      }
      // The loop's coordinate u: the outward displacement of its wall (of each wall of a pair).
      const real u = outward(L.a) * w[L.a].position;
      const auto stiff_step = [&] {  // the step the walls' contact stiffness alone implies
        real c = 0;
        for (int k = 0; k < n; ++k) c += static_cast<real>(contacts(side[k])) / n;
        return mis / (wall_k_ * std::max<real>(c, 1));
      };
      real move;  // outward
      if (L.has_prev && L.prev_mis != mis) {
        move = -mis * (u - L.prev_u) / (mis - L.prev_mis);  // secant on mismatch(u)
      } else {
        move = stiff_step();
      }
      if (!L.has_prev) L.start_u = u;
      L.has_prev = true;
      L.prev_u = u;
      L.prev_mis = mis;
      const real cap = 0.5 * mean_rest_;
      move = std::clamp(move, -cap, cap);
      // Safeguard, for an update from far off (|mismatch| > 5 % of the target): a secant step
      // out of the bracket (a plateau of the force, as when a crack opens across the box and
      // fluid pressure alone holds the halves against the walls), or a bracket that is not
      // halving every two such updates, bisects instead. Only those far-off points make
      // bracket ends: near the target the force is known only to ~1-5 % at a relaxation
      // tolerance of 1e-6 (its ~contacts terms each err by up to tol k a, and the warm start
      // carries history), and a bracket end set by noise would trap the search. There the
      // plain secant goes on.
      const real far = 0.05 * target;
      if (std::fabs(mis) > far) {
        // The mismatch falls as u grows: a step against its sign comes from a secant on
        // noise. Take the small step the contact stiffness implies, the right way, instead.
        if (move * mis < 0) move = std::clamp(stiff_step(), -cap, cap);
        if (mis > 0) {
          L.has_lo = true, L.lo = u;
          if (L.has_hi && L.hi <= u) L.has_hi = false;  // noise: drop the contradicted end
        } else {
          L.has_hi = true, L.hi = u;
          if (L.has_lo && L.lo >= u) L.has_lo = false;
        }
        if (L.has_lo && L.has_hi) {
          const real width = L.hi - L.lo, next = u + move;
          if (!(L.lo < next && next < L.hi) || (L.width2 > 0 && width > 0.5 * L.width2))
            move = 0.5 * (L.lo + L.hi) - u;
          L.width2 = L.width1;
          L.width1 = width;
        }
      }
      // Jacking: the force does not fall as the walls retreat (the lattice follows them,
      // pushed apart by its loads), so no position carries the stress. Stop once the walls
      // have retreated by two mean rest lengths in this call, still pushing too hard and
      // never too softly, instead of walking them away (a strain of 2 a / box would unload
      // any intact lattice many times over).
      if (mis > far && !L.has_hi && u + move - L.start_u > 2 * mean_rest_) {
        total.converged = false;
        return total;
      }
      for (int k = 0; k < n; ++k) w[side[k]].position += outward(side[k]) * move;
    }
    if (ok) return total;
  }
  total.converged = false;  // servo walls did not settle
  return total;
}

RelaxReport Mechanics::relax_once(RelaxScheme scheme) {
  return scheme == RelaxScheme::sor ? relax_sor() : relax_cg();
}

RelaxParams Mechanics::relax_params() const {
  RelaxParams q;
  q.tolerance = params_.tolerance;
  q.max_iterations = params_.max_iterations;
  q.force_scale = force_scale_;
  q.box_width = box_width_;
  q.displacement_tolerance = params_.displacement_tolerance;
  q.omega = params_.omega;
  q.step_cap = params_.step_cap;
  q.check_interval = params_.check_interval;
  q.line_cap = 0.5 * mean_rest_;  // largest move of a line step [m]
  q.kmin = 1e-12 * kmax_;
  return q;
}

RelaxScratch Mechanics::relax_scratch() {
  return {zx_.data(), zy_.data(), dx_.data(), dy_.data(), bond_scratch_.data(),
          spring_diag_.data()};
}

// Block of the sor sweep's colour wavefront (relax.hpp sor_sweep): the few blocks in flight
// (~12 MB at 16 384 particles) stay in cache. Measured in bench_lattice (sor_sweep against
// sor_sweep_plain; on the Zen 5 VM of 22 December blocks of 4 096 ran the sweep 0.90-0.98x as
// fast at >= 10^6 particles, of 65 536 0.77-0.83x).
constexpr index_t sor_wavefront_block = 16384;

const Colouring& Mechanics::colouring() {
  if (colouring_.colour.empty() && p_->size() > 0) colouring_ = colour_bond_graph(*b_, p_->size());
  return colouring_;
}

namespace {
RelaxReport to_report(const RelaxResult& x, RelaxScheme scheme) {
  RelaxReport r;
  r.converged = x.converged;
  r.scheme = scheme;
  r.iterations = x.iterations;
  r.force_evaluations = x.force_evaluations;
  r.residual = x.residual;
  r.initial_residual = x.initial_residual;
  r.last_displacement = x.last_displacement;
  r.displacement_criterion_iteration = x.displacement_criterion_iteration;
  return r;
}
}  // namespace

// Both schemes are the kernel-level drivers of hydrofrac/kernels/relax.hpp on the stores' views.
ColouringView Mechanics::sor_order() {
  const Colouring& c = colouring();
  // The wavefront keeps the working set in cache: on one thread one front, on two threads
  // two fronts, one per thread, in 1 + colours launches a sweep (sor_sweep). Colour after
  // colour streams every array once per colour; it is taken on more than two threads, which
  // two fronts would leave idle. Every order gives the same bits.
  const index_t block = thread_count() <= 2 ? std::max(c.bandwidth, sor_wavefront_block) : 0;
  return {c.members.data(), c.first.data(), c.colours, block};
}

RelaxReport Mechanics::relax_sor() {
  return to_report(hf::relax_sor(space(), p_->view(), b_->view(), b_->incidence(), walls(),
                                 body_force(), sor_order(), relax_params(), relax_scratch()),
                   RelaxScheme::sor);
}

RelaxReport Mechanics::relax_cg() {
  spring_diag_.resize(p_->size());  // cg's alone: a sor run never allocates it
  return to_report(hf::relax_cg(space(), p_->view(), b_->view(), b_->incidence(), walls(),
                                body_force(), relax_params(), relax_scratch()),
                   RelaxScheme::cg);
}

const std::vector<real>& Mechanics::strength_ratios() {
  bond_strength_ratio(space(), p_->view(), b_->view(), bond_scratch_.data());
  return bond_scratch_;
}

void Mechanics::count_breaks(index_t e, index_t step, index_t round, real ratio, BreakReport& r) {
  b_->broken[e] = 1;
  const index_t i = b_->i[e], j = b_->j[e];
  p_->flags[i] |= particle_has_broken;
  p_->flags[j] |= particle_has_broken;
  BreakEvent ev;
  ev.step = step;
  ev.bond = e;
  ev.x = 0.5 * (p_->x[i] + p_->x[j]);
  ev.y = 0.5 * (p_->y[i] + p_->y[j]);
  real ang = std::atan2(p_->y[j] - p_->y[i], p_->x[j] - p_->x[i]);
  if (ang < 0) ang += M_PI;
  if (ang >= M_PI) ang -= M_PI;
  ev.angle = ang;
  ev.ratio = ratio;
  ev.round = round;
  r.events.push_back(ev);
}

BreakReport Mechanics::break_and_relax(index_t step) {
  BreakReport R;
  auto account = [&](const RelaxReport& rr) {
    ++R.relaxations;
    R.iterations += rr.iterations;
    R.force_evaluations += rr.force_evaluations;
    R.converged = R.converged && rr.converged;
    R.last = rr;
  };
  account(relax());
  index_t broken = 0;
  for (;;) {
    const std::vector<real>& ratio = strength_ratios();
    const index_t nb = b_->size();
    if (params_.break_mode == BreakMode::single) {
      index_t best = -1;
      real best_ratio = 1;
      for (index_t e = 0; e < nb; ++e)
        if (ratio[e] > best_ratio) best_ratio = ratio[e], best = e;  // lowest index on ties
      if (best < 0) break;
      if (broken >= params_.max_breaks_per_call) { R.limit_reached = true; break; }
      count_breaks(best, step, R.relaxations - 1, best_ratio, R);
      ++broken;
    } else {
      index_t now = 0;
      for (index_t e = 0; e < nb; ++e) {
        if (ratio[e] > 1) {
          if (broken >= params_.max_breaks_per_call) { R.limit_reached = true; break; }
          count_breaks(e, step, R.relaxations - 1, ratio[e], R);
          ++broken;
          ++now;
        }
      }
      if (now == 0 || R.limit_reached) break;
    }
    account(relax());
    if (!R.last.converged) break;  // the caller decides what to do
  }
  return R;
}

real Mechanics::spring_energy() const {
  return hf::spring_energy(space(), p_->view(), b_->view());
}

real Mechanics::wall_energy() const { return hf::wall_energy(space(), p_->view(), walls()); }

void Mechanics::compute_stress(StressField& out) const {
  const index_t n = p_->size();
  out.sxx.resize(n);
  out.syy.resize(n);
  out.sxy.resize(n);
  out.mean.resize(n);
  out.differential.resize(n);
  out.angle.resize(n);
  particle_stress(space(), p_->view(), b_->view(), b_->incidence(), walls(), area_, out.view());
  stress_invariants(space(), out.view(), out.mean.data(), out.differential.data(), out.angle.data());
}

StressMeans<real> Mechanics::stress_sums() const {
  return stress_invariant_sums(space(), p_->view(), b_->view(), b_->incidence(), walls(), area_);
}

real Mechanics::wall_force(WallSide side) const {
  Walls w = walls();
  w.active &= 1u << static_cast<int>(side);
  const ParticleView p = p_->view();
  const int s = static_cast<int>(side);
  return parallel_reduce(
      space(), p.n,
      [=](index_t q) {
        real fx = 0, fy = 0, kx = 0, ky = 0;
        add_wall_force(w, p.x[q], p.y[q], p.radius[q], fx, fy, kx, ky);
        return s < 2 ? std::fabs(fx) : std::fabs(fy);
      },
      0.0);
}

real Mechanics::wall_length(WallSide side) const {
  const int s = static_cast<int>(side);
  real lo = std::numeric_limits<real>::max(), hi = std::numeric_limits<real>::lowest();
  for (index_t q = 0; q < p_->size(); ++q) {
    const real c = s < 2 ? p_->y[q] : p_->x[q];
    lo = std::min(lo, c - p_->radius[q]);
    hi = std::max(hi, c + p_->radius[q]);
  }
  return p_->size() > 0 ? hi - lo : 0;
}

MechanicsState Mechanics::state() const {
  MechanicsState s;
  s.walls = params_.walls;
  s.pure_shear = params_.pure_shear;
  s.time = time_;
  s.box_area = box_area_;
  s.rng = rng_.state();
  return s;
}

void Mechanics::set_state(const MechanicsState& s) {
  MechanicsParams m = params_;
  m.walls = s.walls;
  m.pure_shear = false;  // box_area_ comes from the state, not from the walls
  set_params(m);
  params_.pure_shear = s.pure_shear;
  time_ = s.time;
  box_area_ = s.box_area;
  if (!s.rng.empty()) rng_.set_state(s.rng);
}

}  // namespace hf
