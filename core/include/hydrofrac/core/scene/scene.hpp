// The scene description every part of hydrofrac consumes: a plain aggregate of sections in
// SI units, filled from a TOML scene file (scene_io.hpp). Defaults follow the paper and
// SPEC.md sections 2-7; ranges and units of every key: scene_to_toml() output, README.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "hydrofrac/core/lattice_orientation.hpp"
#include "hydrofrac/exec/types.hpp"

namespace hf {

inline constexpr real scene_infinity = std::numeric_limits<real>::infinity();

enum class DisorderKind { none, uniform, normal };
enum class RelaxationScheme { sor, cg };
enum class BreakingMode { single, batch };
enum class PressureOperator { conservative, node_k };
enum class PressureIntegrator { peaceman_rachford, backward_euler, rannacher };
enum class CoefficientUpdate { lagged, extrapolated };
enum class BoundaryType { no_flow, dirichlet };
enum class SourceKind { pressure_rate, volume_rate };
enum class LoadingMode { none, extension, compression, pure_shear, uniaxial, servo, velocity };

// The spelling used in scene files ("pure-shear", "node-K", "pr", ...).
std::string_view to_string(LatticeOrientation);
std::string_view to_string(DisorderKind);
std::string_view to_string(RelaxationScheme);
std::string_view to_string(BreakingMode);
std::string_view to_string(PressureOperator);
std::string_view to_string(PressureIntegrator);
std::string_view to_string(CoefficientUpdate);
std::string_view to_string(BoundaryType);
std::string_view to_string(SourceKind);
std::string_view to_string(LoadingMode);

struct SceneInfo {
  std::string name = "unnamed";  // short identifier, used for run directories and messages
  std::string description;       // free text: what the scene shows
  bool operator==(const SceneInfo&) const = default;
};

// [lattice] The spring lattice (SPEC.md section 2).
struct LatticeSection {
  index_t nx = 100;                  // particles per row (rows); spacing a = width / nx
  LatticeOrientation orientation = LatticeOrientation::rows;  // rows: bonds at 0, +-60 deg;
                                     // columns: turned by 90 deg, bonds at 90, +-30 deg
  real width = 1000;                 // box width W [m]
  real height = 1000;                // box height H [m]
  real thickness = 1;                // out-of-plane thickness l [m]
  real depth = 0;                    // depth of the box top below the surface [m] (overburden)
  real young_modulus = 1e10;         // E [Pa]; spring stiffness k = sqrt(3)/2 E l (eq. 1)
  real tensile_strength = 1e7;       // sigma_t [Pa]; spring strength f_c = sigma_t a l
  DisorderKind disorder = DisorderKind::uniform;  // quenched spring-strength disorder
  real disorder_spread = 0.6;        // uniform: f_c (1 + U(-delta, delta)), delta in [0, 1)
  real disorder_sigma = 0.2;         // normal: f_c (1 + sigma N(0, 1)), relative sigma in [0, 1)
  std::int64_t seed = 1;             // RNG seed for all quenched disorder (>= 0)
  real young_modulus_spread = 0;     // per-particle E (1 + U(-s, s)), s in [0, 1); 0 = uniform E
  real wall_stiffness_factor = 1;    // wall stiffness k_w = factor * k (eq. 3)
  real fluid_radius_factor = 1;      // fluid (hydraulic) radius r_f = factor * a / 2
  bool operator==(const LatticeSection&) const = default;
};

// [relaxation] Quasi-static equilibrium of the lattice.
struct RelaxationSection {
  bool enabled = true;               // false: the lattice is frozen (pure diffusion)
  RelaxationScheme scheme = RelaxationScheme::sor;
  real tolerance = 1e-6;             // stop when max |net force| / (k a) < tolerance
  std::int64_t max_iterations = 100000;  // sweeps (sor) or iterations (cg) per relaxation
  real omega = 1.1;                  // over-relaxation factor of sor, in (0, 2)
  real step_cap = 0.1;               // largest particle move per sweep, as a fraction of r
  bool operator==(const RelaxationSection&) const = default;
};

// [breaking] Tensile failure of springs.
struct BreakingSection {
  bool enabled = true;
  BreakingMode mode = BreakingMode::single;  // single: most over-stressed spring, then relax
  bool operator==(const BreakingSection&) const = default;
};

// [fluid.bottom] etc. Pressure boundary condition on one side of the grid.
struct BoundarySide {
  BoundaryType type = BoundaryType::no_flow;
  real value = 0;      // dirichlet: P at t = 0 [Pa] (excess over hydrostatic)
  real ramp_rate = 0;  // dirichlet: dP/dt [Pa/s]; P(t) = value + ramp_rate t
  bool operator==(const BoundarySide&) const = default;
};

// [fluid] Pore-pressure diffusion (SPEC.md section 3) and the coupling constants (section 4).
struct FluidSection {
  bool enabled = false;              // on when the [fluid] section is present
  real mu = 1e-3;                    // dynamic viscosity [Pa s]
  real beta = 4.5e-10;               // fluid compressibility [1/Pa]
  real rho_f = 1000;                 // fluid density [kg/m^3] (buoyancy under gravity)
  real grain_diameter = 2e-6;        // Kozeny-Carman d [m]: K = d^2 (1-rho)^3 / (180 rho^2) (eq. 7)
  real area_factor = 2.0 / 3.0;      // 2D area fraction -> 3D solid fraction (paper section 2.6)
  real solid_fraction_cutoff = 0.15; // solid fraction floor used in Kozeny-Carman (caps K)
  real grid_ratio = 2;               // grid spacing / lattice spacing (>= 1)
  PressureOperator op = PressureOperator::conservative;
  PressureIntegrator integrator = PressureIntegrator::peaceman_rachford;
  std::int64_t rannacher_steps = 2;  // rannacher: backward-Euler steps after each jump
  CoefficientUpdate coefficients = CoefficientUpdate::lagged;
  std::int64_t substeps = 1;         // ADI steps per coupled step (each dt / substeps)
  real initial_pressure = 0;         // P everywhere at t = 0 [Pa]
  BoundarySide bottom, top, left, right;
  bool operator==(const FluidSection&) const = default;
};

// [[source]] A fluid source on the grid.
struct Source {
  SourceKind kind = SourceKind::pressure_rate;
  real x = 0, y = 0;      // centre [m], inside the box
  real radius = 0;        // disc radius [m]; 0 = the single nearest grid node
  real rate = 0;          // pressure-rate: P = min(initial_pressure + rate t, max), rate [Pa/s];
                          // volume-rate: injected volume [m^3/s] (whole thickness l)
  real max = scene_infinity;  // cap on the source pressure [Pa] (inf = none)
  bool operator==(const Source&) const = default;
};

// [[layer]] A horizontal band with modified properties (seals, heterogeneous layers).
struct Layer {
  real y_min = 0, y_max = 0;        // band [m], 0 <= y_min < y_max <= height
  real fluid_radius_factor = 1;     // multiplies the fluid radius of particles in the band
  real permeability_factor = 1;     // multiplies K at grid nodes in the band
  real young_modulus_factor = 1;    // multiplies E of particles in the band
  real strength_factor = 1;         // multiplies f_c of springs with both ends in the band
  bool operator==(const Layer&) const = default;
};

// [gravity] Body force (eqs. 17-19).
struct GravitySection {
  bool enabled = false;       // on when the [gravity] section is present
  real g = 9.81;              // [m/s^2], pointing to -y
  real rho_s = 2500;          // solid density [kg/m^3]; buoyant rho_s - rho_f with fluid
  std::int64_t settle_steps = 0;  // coupled steps under gravity before loading and sources
  bool operator==(const GravitySection&) const = default;
};

// [loading] Walls (SPEC.md section 2). Velocities positive outward.
struct LoadingSection {
  LoadingMode mode = LoadingMode::none;
  real strain_rate = 0;        // extension/compression/pure-shear/uniaxial [1/s] (> 0)
  real stress_x = 0;           // servo: compressive stress of the left/right walls [Pa]; 0 = fixed
  real stress_y = 0;           // servo: compressive stress of the bottom/top walls [Pa]; 0 = fixed
  real velocity_left = 0, velocity_right = 0, velocity_bottom = 0, velocity_top = 0;  // velocity [m/s]
  // Side walls touch the edge particle of every row. The staggered rows alternately end a/2
  // short of the lattice's x extent; without this only every other row touches a side wall
  // and the free edge particles in between are squeezed out (edge cracks under compression).
  bool flush_sides = false;
  // The rock starts under this isotropic compression (confinement at depth) [Pa, >= 0]: the
  // lattice is shrunk uniformly about the box centre by eps0 = (1 - nu_2D) sigma / E_2D =
  // (2/3) sigma / E and the walls start at its shrunk extent (less the overlap that carries
  // sigma), so they hold it there. The loading then adds to it (pure shear: a growing
  // differential stress at that mean stress).
  real confining_stress = 0;
  bool operator==(const LoadingSection&) const = default;
};

// [time]
struct TimeSection {
  real dt = 86400;            // coupled time step [s] (one day)
  std::int64_t steps = 1000;  // coupled steps after settling
  bool operator==(const TimeSection&) const = default;
};

// Names accepted in [output] fields (the default is all of them).
const std::vector<std::string>& output_field_names();

// [output]
struct OutputSection {
  std::int64_t every = 100;             // snapshot every N steps (0 = only the last)
  std::vector<std::int64_t> images;     // steps at which PNG pictures are drawn
  std::int64_t image_every = 0;         // and every N steps (0 = none); always at the end
  std::int64_t checkpoint_every = 0;    // checkpoint every N steps (0 = off)
  real checkpoint_minutes = 10;         // and every T minutes of wall time (0 = off)
  std::vector<std::string> fields = output_field_names();  // optional snapshot fields
  bool operator==(const OutputSection&) const = default;
};

// [sweep] A family of runs of this scene: variant i sets the dotted `key` (any key outside
// [scene], [sweep] and the [[source]]/[[layer]] arrays) to values[i] and is named
// "<name>-<labels[i]>" (label defaults to the index).
using SweepValue = std::variant<std::int64_t, real, bool, std::string>;
struct SweepSection {
  std::string key;                  // e.g. "lattice.fluid_radius_factor"; empty = no sweep
  std::vector<SweepValue> values;
  std::vector<std::string> labels;  // empty or one per value
  bool operator==(const SweepSection&) const = default;
};

struct Scene {
  SceneInfo scene;
  LatticeSection lattice;
  RelaxationSection relaxation;
  BreakingSection breaking;
  FluidSection fluid;
  std::vector<Source> sources;
  std::vector<Layer> layers;
  GravitySection gravity;
  LoadingSection loading;
  TimeSection time;
  OutputSection output;
  SweepSection sweep;
  bool operator==(const Scene&) const = default;
};

// Derived quantities (SI).
inline real lattice_spacing(const LatticeSection& l) { return l.width / l.nx; }  // a [m]
inline real spring_stiffness(const LatticeSection& l) {                           // k [N/m], eq. 1
  return 0.86602540378443864676 * l.young_modulus * l.thickness;
}
inline real spring_strength(const LatticeSection& l) {                            // f_c [N]
  return l.tensile_strength * lattice_spacing(l) * l.thickness;
}
inline real wall_stiffness(const LatticeSection& l) {                             // k_w [N/m]
  return l.wall_stiffness_factor * spring_stiffness(l);
}
inline real grid_spacing_target(const Scene& s) {  // requested Delta [m]; build_grid rounds it
  return s.fluid.grid_ratio * lattice_spacing(s.lattice);
}

}  // namespace hf
