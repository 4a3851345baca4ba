// The speed/accuracy trade-off study (`hydrofrac study`): every accuracy knob measured for
// cost and error, against exact solutions where they exist (relaxation on BENCH-R1 against
// its converged equilibrium, diffusion of a Gaussian pulse, the lattice's elastic constants
// E_2D = 2k/sqrt(3) and nu_2D = 1/3, the lithostatic stress rho_eff g z with
// sigma_h/sigma_v = 1/3) and otherwise against a converged reference run of the same scene
// at the tightest settings. Writes study.csv, study.md and error-versus-cost PNGs. There
// is no float path (hf::real is double), so float vs double is not a knob.
#pragma once
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "hydrofrac/core/fracture_stats.hpp"

namespace hf {

struct StudyOptions {
  bool quick = false;                // a few minutes on two cores: fewer and smaller cases
  std::filesystem::path out = "study";
  std::string scene = "point-source";  // base scene of the coupled group (name or file)
  std::int64_t steps = 0;            // coupled steps (0: the scene's, quick: its first 60 %)
  std::int64_t nx = 0;               // lattice size of the coupled group (0: scene's; quick: 50)
  // Groups to run, in this order: relaxation, diffusion, elastic, lithostatic, coupled
  // (empty: all).
  std::vector<std::string> groups;
};

// One measured setting.
struct StudyRow {
  std::string group;    // relaxation | diffusion | elastic | lithostatic | coupled
  std::string knob;     // the curve: "cg", "sor", "pr dt", "tolerance", "grid ratio", ...
  std::string setting;  // the point on it: "1e-6", "dt x2", ...
  double wall_s = 0;            // wall-clock seconds
  double force_evaluations = 0; // lattice force passes
  double adi_steps = 0;         // ADI steps
  double node_updates = 0;      // ADI steps x grid nodes (the diffusion group's cost)
  double error = 0;             // the group's headline error (relative, see error_measure)
  std::string error_measure;
  // Elastic group (uniaxial squeeze, elastic_constants.hpp): |E/E_2D - 1|, |nu/nu_2D - 1|.
  double young_error = NAN, poisson_error = NAN;
  // Lithostatic group (gravity column, lithostatic_stress.hpp): the worst
  // |sigma_v / (rho_eff g z) - 1| and |mean(sigma_h / sigma_v) / (1/3) - 1|.
  double sigma_v_error = NAN, stress_ratio_error = NAN;
  // Coupled group only (against the reference run):
  double broken = 0, broken_ref = 0;   // broken springs
  double first_failure = -1, first_failure_ref = -1;  // time of the first break [s], -1: none
  double jaccard = 1;                  // |A and B| / |A or B| of the broken-spring sets
  double pressure_l2 = 0, displacement_l2 = 0;  // relative L2 errors of P and u
  FractureStats stats, stats_ref;      // `hydrofrac analyze` of the run and of the reference
};

// Runs the study; progress lines go to `log` (may be empty).
std::vector<StudyRow> run_study(const StudyOptions& o,
                                const std::function<void(const std::string&)>& log = {});

// Writes DIR/study.csv, DIR/study.md and DIR/<group>.png; returns the Markdown tables.
std::string write_study(const std::filesystem::path& dir, const std::vector<StudyRow>& rows);

}  // namespace hf
