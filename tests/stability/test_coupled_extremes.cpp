// The coupled model at the edges of parameter space (issue 8, SPEC.md section 8): tiny and
// large compressibility, tiny and huge time steps, porosity at both cutoffs, permeability
// contrasts of 1e-8, overpressure far beyond the strength, a lattice with every spring
// broken, stiff and soft walls. Each case must run to completion with finite fields,
// particles inside the box and the right qualitative answer, or stop with a diagnosis.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "hydrofrac/core/scene/scene_io.hpp"
#include "hydrofrac/core/simulation.hpp"

namespace {

using namespace hf;

// A small confined point-source scene: 24 particles per row in a 240 m box.
Scene base_scene() {
  return parse_scene_string(R"(
[scene]
name = "extreme"
[lattice]
nx = 24
width = 240.0
height = 240.0
young_modulus = 1e10
tensile_strength = 1e7
seed = 3
[relaxation]
scheme = "cg"
tolerance = 1e-6
max_iterations = 200000
[breaking]
mode = "batch"
[fluid]
integrator = "rannacher"
[fluid.top]
type = "dirichlet"
[fluid.bottom]
type = "dirichlet"
[[source]]
x = 120.0
y = 120.0
rate = 20.0
max = 3e7
[time]
dt = 86400.0
steps = 12
[output]
every = 0
checkpoint_minutes = 0
)",
                            "extreme.toml");
}

struct Outcome {
  std::int64_t steps = 0;
  index_t broken = 0;
  real p_min = 0, p_max = 0;
  std::string failure;  // the diagnosis, if the run stopped
};

// A stop is accepted only with the diagnosis of the coupling instability (the cause), never
// as a particle escape or a NaN.
void expect_completed_or_diagnosed(const Outcome& o, const Scene& s, const std::string& what) {
  if (o.failure.empty()) {
    EXPECT_EQ(o.steps, s.time.steps) << what;
    return;
  }
  EXPECT_NE(o.failure.find("explicit coupling of the undrained source term"), std::string::npos)
      << what << ": " << o.failure;
  EXPECT_NE(o.failure.find("1/(phi beta K) ="), std::string::npos) << o.failure;
}

// Runs the scene, checking after every step that every field is finite and every particle
// is inside the (walled) box.
Outcome run(const Scene& s) {
  Outcome o;
  Simulation sim(s);
  try {
    for (std::int64_t n = 0; n < s.time.steps; ++n) {
      sim.step();
      ++o.steps;
      const auto& p = sim.particles();
      const Walls w = sim.mechanics().walls();
      for (index_t q = 0; q < p.size(); ++q) {
        EXPECT_TRUE(std::isfinite(p.x[q]) && std::isfinite(p.y[q])) << q;
        EXPECT_GE(p.x[q], w.left - p.radius[q]);
        EXPECT_LE(p.x[q], w.right + p.radius[q]);
        EXPECT_GE(p.y[q], w.bottom - p.radius[q]);
        EXPECT_LE(p.y[q], w.top + p.radius[q]);
      }
      if (const PressureGrid* g = sim.grid())
        for (index_t k = 0; k < g->size(); ++k) {
          EXPECT_TRUE(std::isfinite(g->P[k])) << k;
          EXPECT_GT(g->porosity[k], 0.0);
          EXPECT_LT(g->porosity[k], 1.0);
          EXPECT_GT(g->permeability[k], 0.0);
        }
    }
  } catch (const SimulationError& e) {
    o.failure = e.what();
  }
  o.broken = sim.broken_count();
  if (const PressureGrid* g = sim.grid()) {
    o.p_min = *std::min_element(g->P.begin(), g->P.end());
    o.p_max = *std::max_element(g->P.begin(), g->P.end());
  }
  return o;
}

// The source holds P = rate * t, capped: nowhere may P exceed it (the solver's maximum
// principle for the monotone start-up; dilation can only lower P).
void expect_bounded_by_source(const Outcome& o, const Scene& s) {
  const real cap = std::min(s.sources[0].max, s.sources[0].rate * s.time.dt * s.time.steps);
  EXPECT_LE(o.p_max, cap * (1 + 1e-9) + 1e-6);
}

TEST(CoupledExtremes, CompressibilityFromTinyToLarge) {
  for (real beta : {1e-14, 1e-6}) {
    Scene s = base_scene();
    s.fluid.beta = beta;
    const Outcome o = run(s);
    EXPECT_EQ(o.failure, "") << "beta " << beta;
    EXPECT_EQ(o.steps, s.time.steps);
    expect_bounded_by_source(o, s);
  }
}

TEST(CoupledExtremes, TimeStepFromMicrosecondsToDecades) {
  for (real dt : {1e-6, 1e9}) {
    Scene s = base_scene();
    s.time.dt = dt;
    s.sources[0].rate = 2e6 / (dt * s.time.steps);  // the same 2 MPa at the end either way
    const Outcome o = run(s);
    EXPECT_EQ(o.failure, "") << "dt " << dt;
    EXPECT_EQ(o.steps, s.time.steps);
    expect_bounded_by_source(o, s);
    EXPECT_GT(o.p_max, 0.0);
  }
}

TEST(CoupledExtremes, PorosityAtBothCutoffs) {
  // Fluid radius x1.25: tent solid fraction near and above 1 on edges -> the porosity floor;
  // x0.3: solid fraction below the Kozeny-Carman cutoff 0.15 -> K capped.
  // At the floor (phi = 0.01-0.07) 1/(phi beta K) is ~6 or more: the staggered coupling must
  // either stay bounded or stop naming that cause.
  for (real factor : {1.25, 0.3}) {
    Scene s = base_scene();
    s.lattice.fluid_radius_factor = factor;
    const Outcome o = run(s);
    if (factor < 1) {
      EXPECT_EQ(o.failure, "") << "fluid radius factor " << factor;
      expect_bounded_by_source(o, s);
    } else {
      expect_completed_or_diagnosed(o, s, "porosity floor");
      EXPECT_GT(Simulation(s).coupling_strength(), 1.0);  // the unstable regime
    }
  }
  Simulation lo([] {
    Scene s = base_scene();
    s.lattice.fluid_radius_factor = 0.3;
    return s;
  }());
  const PressureGrid& g = *lo.grid();
  const real kcap = kozeny_carman(0.15, lo.scene().fluid.grain_diameter, 0.15);
  for (index_t k = 0; k < g.size(); ++k) EXPECT_LE(g.permeability[k], kcap * (1 + 1e-12));
}

TEST(CoupledExtremes, PermeabilityContrastOf1e8) {
  Scene s = base_scene();
  Layer seal;
  seal.y_min = 60, seal.y_max = 80, seal.permeability_factor = 1e-8;
  s.layers.push_back(seal);
  const Outcome o = run(s);
  EXPECT_EQ(o.failure, "");
  expect_bounded_by_source(o, s);
}

TEST(CoupledExtremes, OverpressureFarBeyondStrengthBreaksEverythingNearTheSource) {
  Scene s = base_scene();
  s.sources[0].rate = 1e4;  // 864 MPa per step, capped at 3 GPa: 300 x the strength
  s.sources[0].max = 3e9;
  s.time.steps = 6;
  const Outcome o = run(s);
  EXPECT_GT(o.broken, 100);  // a large part of the ~1.8k springs
  // Once the lattice is shattered its drained modulus vanishes and the explicit coupling is
  // unstable: the run must stop naming that cause, or complete bounded.
  expect_completed_or_diagnosed(o, s, "overpressure");
  if (o.failure.empty()) expect_bounded_by_source(o, s);
}

TEST(CoupledExtremes, LatticeWithEverySpringBroken) {
  Scene s = base_scene();
  Simulation sim(s);
  for (auto& b : sim.bonds().broken) b = 1;
  for (int n = 0; n < 6; ++n) ASSERT_NO_THROW(sim.step());
  const auto& p = sim.particles();
  const Walls w = sim.mechanics().walls();
  for (index_t q = 0; q < p.size(); ++q) {
    ASSERT_TRUE(std::isfinite(p.x[q]) && std::isfinite(p.y[q]));
    EXPECT_GE(p.x[q], w.left - p.radius[q]);
    EXPECT_LE(p.x[q], w.right + p.radius[q]);
  }
  for (real P : sim.grid()->P) ASSERT_TRUE(std::isfinite(P));
}

TEST(CoupledExtremes, StiffAndSoftWalls) {
  for (real factor : {1e4, 1e-4}) {
    Scene s = base_scene();
    s.lattice.wall_stiffness_factor = factor;
    const Outcome o = run(s);
    EXPECT_EQ(o.failure, "") << "wall stiffness factor " << factor;
    EXPECT_EQ(o.steps, s.time.steps);
  }
}

TEST(CoupledExtremes, RemoteStressFarBelowThePorePressureStopsWithTheJackingDiagnosis) {
  // The box held between two servo walls (a remote vertical stress): at 0.1 MPa against a
  // source of up to 30 MPa the pore pressure pushes the fractured box apart harder than the
  // walls may push back, so no wall position carries the stress. The run must stop naming
  // that (hydraulic jacking across a cut), not wander. At 100 MPa the walls hold it all.
  for (real stress : {1e5, 1e8}) {
    Scene s = base_scene();
    s.loading.mode = LoadingMode::servo;
    s.loading.stress_y = stress;
    s.time.steps = 16;  // the 0.1 MPa run stops at step 13
    const Outcome o = run(s);
    if (stress < 1e6) {
      EXPECT_NE(o.failure.find("the servo walls did not settle"), std::string::npos) << o.failure;
      EXPECT_NE(o.failure.find("hydraulic jacking): across y ="), std::string::npos) << o.failure;
    } else {
      EXPECT_EQ(o.failure, "") << "remote stress " << stress;
      EXPECT_EQ(o.steps, s.time.steps);
      EXPECT_GT(o.broken, 0);
    }
  }
}

TEST(CoupledExtremes, NonConvergingRelaxationStopsWithADiagnosis) {
  Scene s = base_scene();
  s.relaxation.max_iterations = 1;
  s.relaxation.tolerance = 1e-12;
  const Outcome o = run(s);
  EXPECT_NE(o.failure.find("relaxation did not converge"), std::string::npos) << o.failure;
  EXPECT_NE(o.failure.find("step 1"), std::string::npos) << o.failure;
}

}  // namespace
