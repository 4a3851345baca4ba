// The coupled hydro-mechanical stepper (SPEC.md section 5, the paper's Fig. 4), built from a
// Scene. Per step: loading (walls, ramps), particles -> grid, ADI pressure step(s), grid ->
// particles (seepage forces), relaxation with breaking, diagnostics. A scene allocates and
// runs only the stages its physics needs: no grid without [fluid], no relaxation when the
// lattice is frozen, no body force without [gravity].
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hydrofrac/core/staggered_vector.hpp"
#include "hydrofrac/core/grid_coupling.hpp"
#include "hydrofrac/core/lattice_builder.hpp"
#include "hydrofrac/core/mechanics.hpp"
#include "hydrofrac/core/pressure_grid.hpp"
#include "hydrofrac/core/pressure_solver.hpp"
#include "hydrofrac/core/scene/scene.hpp"

namespace hf {

namespace io {
class CheckpointWriter;
class CheckpointReader;
}  // namespace io

// What one coupled step did (one row of history.csv).
struct StepRecord {
  std::int64_t step = 0;        // 1-based index of the step just completed
  real time = 0;                // simulated time at its end [s]
  index_t new_breaks = 0;
  index_t broken_total = 0;
  real mean_stress = 0;         // particle mean of (s1 + s2)/2 [Pa], positive extensional
  real differential_stress = 0; // particle mean of s1 - s2 [Pa]
  real source_pressure = 0;     // pressure held at the first source [Pa] (0 without)
  real seepage_fx = 0, seepage_fy = 0;  // summed seepage force on all particles [N/m]
  index_t relax_iterations = 0; // summed over the relaxations of this step
  index_t force_evaluations = 0;
  real relax_residual = 0;      // max |F| / (k a) after the last relaxation
  real relax_displacement = 0;  // the original code's criterion: last sweep move / width
  bool relax_converged = true;
  double wall_time = 0;         // wall-clock seconds spent in this step
};

// Thrown when a run goes numerically wrong (NaN/Inf, particles escaping the box, a
// relaxation that does not converge): the message names the field, where and the step.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Simulation {
 public:
  // Validates the scene (SceneError) and builds lattice, strengths, walls and, with
  // [fluid], the grid, coupling and pressure solver.
  explicit Simulation(const Scene& scene);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // The gravity settling stage (gravity.settle_steps relaxations under gravity with fixed
  // walls, no fluid loading); done once, before the first step. No-op without gravity.
  void settle();
  bool settled() const { return settled_; }

  // One coupled step (settles first if needed). Throws SimulationError when the state goes
  // wrong numerically (the state is left as it was found wrong, for diagnosis).
  StepRecord step();

  std::int64_t step_index() const { return step_; }  // steps done
  std::int64_t total_steps() const { return scene_.time.steps; }
  real time() const { return time_; }
  const Scene& scene() const { return scene_; }

  ParticleStore& particles() { return lattice_.particles; }
  const ParticleStore& particles() const { return lattice_.particles; }
  BondStore& bonds() { return lattice_.bonds; }
  const BondStore& bonds() const { return lattice_.bonds; }
  const Lattice& lattice() const { return lattice_; }
  Mechanics& mechanics() { return *mechanics_; }
  const Mechanics& mechanics() const { return *mechanics_; }
  bool has_fluid() const { return grid_.has_value(); }
  PressureGrid* grid() { return grid_ ? &*grid_ : nullptr; }
  const PressureGrid* grid() const { return grid_ ? &*grid_ : nullptr; }
  const GridCoupling* coupling() const { return coupling_.get(); }
  PressureSolver* pressure_solver() { return solver_.get(); }

  // Reference (initial) positions, for displacement fields [m].
  // Displacement of every particle from its as-built position [m] (into ux, uy, resized).
  void displacements(std::vector<real>& ux, std::vector<real>& uy) const;
  // Per-particle virial stress of the current state (computed on demand).
  StressField stress() const;  // computed on demand (output only: 6 values per particle)
  // Breaking events of the whole run, in order (time filled in).
  struct Event {
    BreakEvent event;
    real time;
  };
  const std::vector<Event>& events() const { return events_; }
  std::size_t events_in_last_step() const { return last_step_events_; }
  // Springs broken per step (for the episode count).
  const std::vector<index_t>& breaks_per_step() const { return breaks_per_step_; }
  index_t broken_count() const { return broken_total_; }
  // Centre of the first source, or the box centre [m].
  std::pair<real, real> source_position() const;

  // Checkpoint: the complete state (stores, walls, RNG, pressure, solver start-up, step,
  // time, events) under the writer's root; restoring it into a Simulation built from the
  // same scene continues bit-identically.
  void save(io::CheckpointWriter& w) const;
  void restore(const io::CheckpointReader& r);

  std::string coupling_instability_note() const;  // the cause, for diagnoses
  // Checks every field for NaN/Inf and every particle for leaving the box (a margin of a
  // few lattice spacings); throws SimulationError with the diagnosis.
  void check_state() const;

  // 1 / (phi beta K_dr): the strength of the undrained poro-elastic coupling against the
  // lattice's drained bulk modulus K_dr = 3/4 E (mean grid porosity). The explicit staggered
  // step is stable below about 1. 0 without fluid.
  real coupling_strength() const;
  // The largest pressure the scene imposes now (sources, Dirichlet sides, initial P, or
  // all injected fluid in one node), or the tensile strength if larger [Pa].
  real imposed_pressure_scale() const;

 private:
  void build_mechanics();
  void flush_side_contacts();        // loading.flush_sides: every row (column) touches the walls
  void apply_confinement();          // loading.confining_stress: the lattice starts shrunk
  void confine_walls();              // ... and the walls start in by their penalty overlap
  std::string jacking_note() const;  // why servo walls fail under a strong source
  void build_fluid();
  void extrapolate_coefficients();
  StepRecord diagnostics(const BreakReport& br, index_t relax_iters, index_t evals);

  Scene scene_;
  Lattice lattice_;
  std::unique_ptr<Mechanics> mechanics_;
  std::optional<PressureGrid> grid_;
  std::unique_ptr<GridCoupling> coupling_;
  std::unique_ptr<PressureSolver> solver_;
  // The last deposit (extrapolated coefficients).
  staggered_vector<real> prev_porosity_, prev_permeability_;
  std::vector<Event> events_;
  std::vector<index_t> breaks_per_step_;
  std::size_t last_step_events_ = 0;
  index_t broken_total_ = 0;
  std::int64_t step_ = 0;
  real time_ = 0;
  bool settled_ = false;
  real box_margin_ = 0;
};

// Mechanics parameters for a scene (walls at the lattice's extents, gravity, servo walls).
MechanicsParams mechanics_params(const Scene& s, const Lattice& lattice);

}  // namespace hf
