// Lattice mechanics (SPEC.md section 2): walls, gravity, relaxation to static equilibrium
// (the original "sor" scheme and a fast preconditioned nonlinear CG), the breaking loop
// (single / batch) and the virial stress. One Mechanics object per lattice; the coupled
// stepper calls, per step: advance_walls(dt); (set p.fext_x/y); break_and_relax(step).
// Units SI per unit thickness; stresses positive = EXTENSIONAL.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hydrofrac/core/bond_colouring.hpp"
#include "hydrofrac/core/bond_store.hpp"
#include "hydrofrac/core/particle_store.hpp"
#include "hydrofrac/core/strength_disorder.hpp"
#include "hydrofrac/kernels/lattice_forces.hpp"
#include "hydrofrac/kernels/lattice_stress.hpp"
#include "hydrofrac/kernels/relax.hpp"

namespace hf {

enum class RelaxScheme { sor, cg };
enum class BreakMode { single, batch };
enum class WallSide : int { left = 0, right = 1, bottom = 2, top = 3 };

// Eq. (1): spring stiffness from Young's modulus E [Pa] and thickness l [m].
inline real spring_stiffness(real young_modulus, real thickness = 1) {
  return 0.86602540378443864676 * young_modulus * thickness;
}

struct WallSpec {
  bool active = false;
  real position = 0;  // [m] (x for left/right, y for bottom/top)
  real velocity = 0;  // [m/s], > 0 towards +x / +y
  // Servo (Appendix B): the wall moves during relax() until the normal stress it carries
  // equals `stress` [Pa] (positive = extensional as everywhere; a confining remote stress
  // is negative). The force is stress * length, length = the lattice extent along the wall.
  bool servo = false;
  real stress = 0;
};

struct MechanicsParams {
  RelaxScheme scheme = RelaxScheme::cg;
  real tolerance = 1e-8;            // converged: max |F| / (k a) over free particles below it
  index_t max_iterations = 200000;  // sweeps (sor) or iterations (cg) per relaxation
  real omega = 1.1;                 // sor over-relaxation, in (0, 2)
  real step_cap = 0.1;              // sor: largest move per particle step, fraction of its radius
                                    // (cg caps a line step at half the mean rest length)
  real displacement_tolerance = 1e-7;  // the original criterion: max sweep move / box width
  index_t check_interval = 10;      // sor: true residual every this many sweeps
  real force_scale = 0;             // k a [N]; 0 = the largest bond k times the mean rest length
  real box_width = 0;               // for the displacement criterion; 0 = lattice extent in x
  real wall_stiffness = 0;          // k_w [N/m]; 0 = the largest bond k
  std::array<WallSpec, 4> walls{};  // left, right, bottom, top
  bool pure_shear = false;          // bottom/top follow left/right so the box area stays constant
  // Gravity (eqs. 17-20): body force (0, -rho_eff g A_i l) per particle, rho_eff = rho_s - rho_f.
  real gravity = 0;                 // g [m/s^2], >= 0
  real solid_density = 0;           // rho_s [kg/m^3]
  real fluid_density = 0;           // rho_f [kg/m^3] (0 when dry)
  real particle_area = 0;           // A_i [m^2]; 0 = sqrt(3)/2 a^2 (a = mean rest length)
  real thickness = 1;               // l [m]
  BreakMode break_mode = BreakMode::single;
  index_t max_breaks_per_call = 1000000;  // safety limit of the breaking loop
  real servo_tolerance = 1e-6;      // relative stress mismatch of servo walls
  index_t servo_max_iterations = 60;
  index_t min_parallel = 4096;      // loops shorter than this run serially (Threads space)
};

// Throws std::invalid_argument naming the first bad parameter.
void validate(const MechanicsParams& m);

struct RelaxReport {
  bool converged = false;            // residual <= tolerance within max_iterations
  RelaxScheme scheme = RelaxScheme::cg;
  index_t iterations = 0;            // sweeps (sor) / CG iterations
  index_t force_evaluations = 0;     // full force passes (a sor sweep counts as one)
  real residual = 0;                 // final max |F| / (k a) over free particles
  real initial_residual = 0;
  real last_displacement = 0;        // largest move in the last sweep/step / box width
  index_t displacement_criterion_iteration = -1;  // first sweep where that fell below the
                                                  // original criterion (-1: never)
  index_t servo_iterations = 0;      // outer servo-wall updates
};

struct BreakEvent {
  index_t step = 0;       // caller's step number
  index_t bond = 0;
  real x = 0, y = 0;      // bond midpoint [m]
  real angle = 0;         // spring angle from +x [rad] in [0, pi); the crack runs perpendicular
  real ratio = 0;         // tension / strength when it broke (> 1)
  index_t round = 0;      // breaking round within the break_and_relax call (0 = first)
};

struct BreakReport {
  std::vector<BreakEvent> events;
  index_t relaxations = 0;
  index_t iterations = 0;          // summed over the relaxations
  index_t force_evaluations = 0;
  bool converged = true;           // every relaxation converged
  bool limit_reached = false;      // stopped at max_breaks_per_call with springs still over strength
  RelaxReport last;                // the final relaxation
};

// Everything beyond particles and bonds that a checkpoint needs to resume bit-identically.
struct MechanicsState {
  std::array<WallSpec, 4> walls{};  // left, right, bottom, top: active, position, velocity, servo
  bool pure_shear = false;
  real time = 0;       // accumulated advance_walls time [s]
  real box_area = 0;   // pure shear reference area
  std::string rng;     // strength generator state
};

struct StressField {
  std::vector<real> sxx, syy, sxy;  // [Pa], positive extensional
  std::vector<real> mean;           // (s1 + s2) / 2 [Pa]
  std::vector<real> differential;   // s1 - s2 >= 0 [Pa]
  std::vector<real> angle;          // direction of s1 (most extensional) from +x [rad]
  StressView view();
};

class Mechanics {
 public:
  // The stores are referenced, not owned: they must outlive this object and not be resized.
  // Needs bonds.build_incidence(). Validates params (throws std::invalid_argument).
  Mechanics(ParticleStore& particles, BondStore& bonds, const MechanicsParams& params);

  const MechanicsParams& params() const { return params_; }
  void set_params(const MechanicsParams& params);  // validated
  real force_scale() const { return force_scale_; }
  real wall_stiffness() const { return wall_k_; }
  // The bond-graph colouring of sor, built on first use (cg runs never allocate it).
  const Colouring& colouring();
  // The order relax_sor sweeps in on the current thread count: the colour wavefront on one
  // thread, colour after colour on more (the same bits either way).
  ColouringView sor_order();
  Walls walls() const;
  BodyForce body_force() const;

  // Wall control: position [m], velocity [m/s]; servo stress [Pa] (positive extensional).
  void set_wall(WallSide side, const WallSpec& w);
  const WallSpec& wall(WallSide side) const { return params_.walls[static_cast<int>(side)]; }
  // Activates the wall at the lattice's disc extent on that side (touching, no overlap).
  void place_wall_at_extent(WallSide side);
  // Presets, strain rate [1/s] > 0, setting all four wall velocities: left/right walls move
  // apart (extension) or together (compression) at rate*width/2 each, bottom/top still;
  // pure shear: left/right apart, bottom/top together at constant area; uniaxial:
  // bottom/top together at rate*height/2, left/right still. Set walls active first.
  void set_extension(real rate);
  void set_compression(real rate);
  void set_pure_shear(real rate);
  void set_uniaxial(real rate);
  // Moves every non-servo wall by velocity * dt (pure shear keeps the area exactly).
  void advance_walls(real dt);

  // Strengths with quenched disorder (drawn serially, seeded).
  void assign_strengths(const StrengthDisorder& d);
  StrengthRng& rng() { return rng_; }

  // Net force into particles.fx/fy (two passes: per bond, then the per-particle CSR gather;
  // measured ~1.3-2x faster than the fused gather, which sor uses particle by particle; on a
  // perfect lattice, bonds.incidence().lattice, the stencil form: same bits); returns
  // max |F| / (k a) over free particles.
  real compute_forces();
  // Relax to equilibrium with the configured scheme (or `scheme`): walls, body force and the
  // particles' fext_x/fext_y (seepage forces) all act; fixed particles stay put. With servo
  // walls, relaxations alternate with safeguarded secant updates of the servo positions
  // until each carries its stress (servo_tolerance); two opposing servo walls move together
  // and carry the mean of their two stresses (a net load along their axis is the difference
  // of their forces). Non-convergence is reported (converged = false), never thrown: the
  // caller decides; that includes walls that retreat 2 mean rest lengths in one call and
  // still push too hard (jacking: the lattice follows them).
  RelaxReport relax();
  RelaxReport relax(RelaxScheme scheme);
  // relax, break (single: the most over-stressed spring, batch: all over strength), relax,
  // repeat until no intact spring is over strength. Events carry `step`.
  BreakReport break_and_relax(index_t step);
  // Tension / strength of every bond (0 for broken ones). The array is the relaxation's
  // per-bond scratch: valid until the next relax / compute_forces.
  const std::vector<real>& strength_ratios();

  // Energies [J/m]: springs + contacts, walls.
  real spring_energy() const;
  real wall_energy() const;
  // Virial stress of every particle and its invariants (positive extensional).
  void compute_stress(StressField& out) const;
  // Sums over particles of the mean and differential stress [Pa], without the field.
  StressMeans<real> stress_sums() const;
  real particle_area() const { return area_; }
  // Total normal force the wall exerts on the lattice [N/m] (>= 0, pushing inward).
  real wall_force(WallSide side) const;
  // Length of lattice along a wall (the extent of the discs across the other axis) [m].
  real wall_length(WallSide side) const;
  // The inward force a servo wall is held at: -stress * wall_length [N/m] (> 0 pushing in).
  real servo_target(WallSide side) const { return -wall(side).stress * wall_length(side); }

  MechanicsState state() const;
  void set_state(const MechanicsState& s);

 private:
  Threads space() const { return Threads{params_.min_parallel}; }
  RelaxReport relax_once(RelaxScheme scheme);
  RelaxReport relax_sor();
  RelaxReport relax_cg();
  RelaxParams relax_params() const;  // the kernel drivers' parameters from params_
  RelaxScratch relax_scratch();      // views of zx_ .. dy_, bond_scratch_, spring_diag_
  void count_breaks(index_t bond, index_t step, index_t round, real ratio, BreakReport& r);

  ParticleStore* p_;
  BondStore* b_;
  MechanicsParams params_;
  Colouring colouring_;
  StrengthRng rng_;
  real kmax_ = 1, force_scale_ = 1, wall_k_ = 1, area_ = 1, box_width_ = 1, mean_rest_ = 1;
  real time_ = 0, box_area_ = 0;
  std::vector<real> zx_, zy_, dx_, dy_;  // CG vectors
  std::vector<real> spring_diag_;        // cg's Jacobi diagonal, springs' share
  // One value per bond, shared: tension / length in the two-pass force, then the strength
  // ratios of the breaking rule (which are read before the next relaxation).
  std::vector<real> bond_scratch_;
};

const char* to_string(RelaxScheme s);
const char* to_string(BreakMode m);

}  // namespace hf
