// Host orchestration of the pore-pressure solve, eq. (9) by ADI (Appendix A, SPEC.md §3):
// fluid parameters, per-side boundary conditions, pressure-held and volume-rate sources,
// the choice of integrator (Peaceman-Rachford, backward-Euler splitting, Rannacher start-up)
// and of operator (conservative, node-K), scratch ownership and argument checking.
#pragma once
#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "hydrofrac/core/staggered_vector.hpp"
#include "hydrofrac/kernels/adi_step.hpp"
#include "hydrofrac/kernels/pressure_adi.hpp"
#include "hydrofrac/kernels/views.hpp"

namespace hf {

// Fluid properties (SI).
struct FluidParams {
  real mu = 1e-3;               // dynamic viscosity [Pa s] (water)
  real beta = 4.5e-10;          // compressibility [1/Pa] (water)
  real rho_f = 1000;            // density [kg/m^3] (for callers: gravity, Reynolds number)
  real grain_diameter = 1e-6;   // Kozeny-Carman d, eq. 7 [m] (used by the coupling)
};

// One side of the box. Dirichlet: P = value + rate * t [Pa]; no-flow: zero flux through the
// side (the boundary nodes keep half a control area and no outer face).
struct SideBC {
  enum class Kind { no_flow, dirichlet };
  Kind kind = Kind::no_flow;
  real value = 0;  // [Pa] at t = 0
  real rate = 0;   // [Pa/s]
  static SideBC no_flow() { return {}; }
  static SideBC dirichlet(real value, real rate = 0) { return {Kind::dirichlet, value, rate}; }
  real at(real t) const { return value + rate * t; }
};

// west: i = 0, east: i = nx-1, south: j = 0, north: j = ny-1. Where two Dirichlet sides
// meet, the corner takes the south/north value.
struct BoundaryConditions {
  SideBC west, east, south, north;
};

// The paper's point source: the nodes within `radius` of (x, y) (the nearest node if none)
// are held at P = min(p0 + rate * t, cap) [Pa].
struct PressureSource {
  real x = 0, y = 0;  // [m]
  real radius = 0;    // [m]
  real rate = 0;      // [Pa/s]
  real p0 = 0;        // [Pa]
  real cap = std::numeric_limits<real>::infinity();  // [Pa]
  real at(real t) const { return std::min(p0 + rate * t, cap); }
};

// Volume-rate injection [m^3/s per m of thickness] spread over the control areas of the
// nodes within `radius` of (x, y) (the nearest node if none). Negative = extraction.
struct VolumeSource {
  real x = 0, y = 0;
  real radius = 0;
  real volume_rate = 0;
};

struct Sources {
  std::vector<PressureSource> held;       // at most max_fixed_codes - 5
  std::vector<VolumeSource> injection;
};

enum class AdiScheme {
  peaceman_rachford,  // second order, unconditionally stable, not monotone (App. A)
  backward_euler,     // implicit x then implicit y: first order, monotone at any alpha
  rannacher,          // PR after `rannacher_steps` steps of two BE-split half steps
};
enum class DiffusionOperator {
  conservative,  // div[(1 + beta P)(K/mu) grad P], harmonic-mean faces (default)
  node_k,        // (1 + beta P)(K/mu) lap P with the node's own K (legacy, App. A)
};

struct PressureSolverOptions {
  AdiScheme scheme = AdiScheme::rannacher;
  DiffusionOperator op = DiffusionOperator::conservative;
  int substeps = 1;         // ADI steps per call of step(); coefficients re-lagged each
  int rannacher_steps = 2;  // full steps done as 2 BE half steps after a jump
  bool solid_velocity = true;   // use the grid's vsx, vsy (when non-null) in eq. 9
  bool validate_fields = true;  // check porosity > 0, K >= 0, finite P before each step
  index_t slots = 8;            // parallel work items per half step (scratch per item:
                                // 4 per thread balance two threads; results do not depend on it)
};

class PressureSolver {
 public:
  PressureSolver(FluidParams fluid, BoundaryConditions bc, Sources sources = {},
                 PressureSolverOptions options = {});

  // Advances g.P from time t to t + dt (options().substeps ADI steps). Reads porosity,
  // permeability and (optionally) vsx, vsy; writes P only. Throws std::invalid_argument.
  void step(GridView g, real dt, real t);

  // Restart the Rannacher start-up (call after a jump: a boundary value step, a fracture).
  void notify_jump() { startup_left_ = options_.rannacher_steps; }
  // Start-up steps still to do (part of the state a checkpoint must keep).
  int startup_remaining() const { return startup_left_; }
  void set_startup_remaining(int n) { startup_left_ = n; }

  // Stored fluid sum_n V_n phi_n beta P_n [m^3 per m of thickness]: the quantity the
  // scheme conserves exactly (with no-flow sides) while phi is constant in time.
  real stored_fluid(GridView g) const;
  // Total injected volume rate sum Q [m^3/s per m].
  real injection_rate() const;

  // For the reference solvers and tests: lagged coefficients at the start of a step from
  // time t (valid until the next call), the held values at time t.
  PressureCoeffView prepare(GridView g, real t);
  FixedValues<real> fixed_values(real t) const;

  const PressureSolverOptions& options() const { return options_; }
  PressureSolverOptions& options() { return options_; }
  const FluidParams& fluid() const { return fluid_; }
  BoundaryConditions& boundary_conditions() { return bc_; }
  Sources& sources() { return sources_; }
  // Rebuild fixed-node codes and injection weights (after editing bc or sources).
  void invalidate_layout() { layout_nx_ = -1; }
  // Fixed-node codes of the current layout (0 free, else an index into fixed_values()).
  const std::vector<std::uint8_t>& fixed_codes() const { return fixed_; }

 private:
  void build_layout(GridView g);
  void validate(GridView g, real dt, real t) const;
  void adi(GridView g, real dt, real t, AdiMethod method);
  void pr_step(GridView g, real dt, real t);
  void set_held(real* out, real t) const;
  void be_step(GridView g, real dt, real t);

  FluidParams fluid_;
  BoundaryConditions bc_;
  Sources sources_;
  PressureSolverOptions options_;
  int startup_left_ = 0;

  index_t layout_nx_ = -1, layout_ny_ = -1;
  real layout_dx_ = 0, layout_x0_ = 0, layout_y0_ = 0;
  std::vector<std::uint8_t> fixed_;
  std::vector<index_t> fixed_nodes_;
  staggered_vector<real> injection_;  // Q / V per node [1/s]
  bool has_injection_ = false;
  staggered_vector<real> t_x_, t_y_, rc_, src_, p_star_, scratch_;
};

}  // namespace hf
