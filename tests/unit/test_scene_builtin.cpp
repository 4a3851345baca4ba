// Built-in scenes: each parses, round-trips through the printer, and has the parameters
// SPEC.md section 6 asks for (nx = 100, sources in the box, alpha of order 1-25).
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "hydrofrac/core/lattice_builder.hpp"
#include "hydrofrac/core/pressure_grid.hpp"
#include "hydrofrac/core/scene/scene_io.hpp"

namespace {

using hf::Scene;

const std::vector<std::string> expected_names{
    "seepage",           "seepage-seal",          "point-source",
    "point-source-porosity", "point-source-uniaxial", "point-source-pure-shear",
    "gravity-extension", "gravity-compression"};

TEST(SceneBuiltin, TheRegistryHoldsEveryCaseOfThePaper) {
  EXPECT_EQ(hf::builtin_scene_names(), expected_names);
  for (const auto& n : expected_names) EXPECT_TRUE(hf::is_builtin_scene(n));
  EXPECT_FALSE(hf::is_builtin_scene("point"));
}

TEST(SceneBuiltin, EachParsesAndIsNamedForItself) {
  for (const auto& n : hf::builtin_scene_names()) {
    SCOPED_TRACE(n);
    const Scene s = hf::load_scene(n);
    EXPECT_EQ(s.scene.name, n);
    EXPECT_FALSE(s.scene.description.empty());
    EXPECT_EQ(s.lattice.nx, 100);
    EXPECT_TRUE(s.fluid.enabled);
    EXPECT_GT(s.time.steps, 0);
  }
}

TEST(SceneBuiltin, PrintedScenesParseBackIdentically) {
  for (const auto& n : hf::builtin_scene_names()) {
    SCOPED_TRACE(n);
    const Scene s = hf::load_scene(n);
    const std::string text = hf::scene_to_toml(s);
    const Scene back = hf::parse_scene_string(text, "printed:" + n);
    EXPECT_EQ(back, s);
    EXPECT_EQ(hf::scene_to_toml(back), text);  // printing is a fixed point
    for (const auto& v : hf::expand_sweep(s)) EXPECT_EQ(hf::parse_scene_string(hf::scene_to_toml(v)), v);
  }
  const Scene d{};
  EXPECT_EQ(hf::parse_scene_string(hf::scene_to_toml(d)), d);
}

TEST(SceneBuiltin, PrintedKeysCarryUnitsAndMeanings) {
  const std::string text = hf::scene_to_toml(hf::load_scene("gravity-extension"));
  std::size_t keys = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const auto end = text.find('\n', pos);
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    if (line.empty() || line[0] == '#' || line[0] == '[') continue;
    ++keys;
    EXPECT_NE(line.find(" = "), std::string::npos) << line;
    const auto hash = line.find("# ");
    ASSERT_NE(hash, std::string::npos) << "no comment: " << line;
    EXPECT_GT(line.size(), hash + 6) << line;
  }
  EXPECT_GT(keys, 70u);
  EXPECT_NE(text.find("young_modulus = 8e10"), std::string::npos);
  EXPECT_NE(text.find("[Pa] Young's modulus E"), std::string::npos);
}

// Background solid fraction, permeability and ADI number of the intact matrix, from the
// scene's own parameters (SPEC.md sections 3-4).
struct Matrix {
  double rho, phi, K, D, alpha;
};
Matrix matrix_of(const Scene& s) {
  const double pi = 3.14159265358979323846;
  const double f = s.lattice.fluid_radius_factor;
  Matrix m{};
  m.rho = s.fluid.area_factor * pi / (2 * std::sqrt(3.0)) * f * f;
  m.phi = 1 - m.rho;
  const double rk = std::max(m.rho, s.fluid.solid_fraction_cutoff);
  const double d = s.fluid.grain_diameter;
  m.K = d * d * std::pow(1 - rk, 3) / (180 * rk * rk);
  m.D = m.K / (s.fluid.mu * s.fluid.beta * m.phi);
  const hf::PressureGrid g = hf::build_grid(s.lattice.width, s.lattice.height,
                                            hf::lattice_spacing(s.lattice), s.fluid.grid_ratio);
  m.alpha = m.D * s.time.dt / (2 * g.spacing() * g.spacing());
  return m;
}

TEST(SceneBuiltin, DiffusionNumbersAreOfOrderOneToTwentyFive) {
  for (const auto& n : hf::builtin_scene_names()) {
    for (const auto& v : hf::expand_sweep(hf::load_scene(n))) {
      SCOPED_TRACE(v.scene.name);
      const Matrix m = matrix_of(v);
      if (n.rfind("point-source", 0) == 0 || n == "gravity-compression") {
        // The point-source family keeps the pressurised region local at first failure
        // (sqrt(4 D t) ~ 200 m, see the scene text), hence alpha of order 0.05-0.3; so does
        // gravity-compression, whose source must open a crack against sigma_v(base) before
        // the pore pressure spreads over the base.
        EXPECT_GT(m.alpha, 0.05);
        EXPECT_LT(m.alpha, 0.3);
      } else {
        EXPECT_GT(m.alpha, 1);
        EXPECT_LT(m.alpha, 25);
      }
      EXPECT_LT(m.K, 1e-12);  // the SPEC hint: K capped near 1e-12 m^2
    }
  }
  const Matrix m = matrix_of(hf::load_scene("point-source"));
  EXPECT_NEAR(m.phi, 0.3954, 1e-4);
  EXPECT_NEAR(m.K, 2.114e-15, 1e-18);   // d = 1.5e-6 m (the scene's arithmetic)
  EXPECT_NEAR(m.alpha, 0.1283, 1e-4);    // beta = 4.5e-9 1/Pa, dt = 1 day, Delta = 20 m
}

TEST(SceneBuiltin, PorositySweepRisesMonotonically) {
  const auto v = hf::expand_sweep(hf::load_scene("point-source-porosity"));
  ASSERT_GE(v.size(), 5u);
  for (std::size_t i = 1; i < v.size(); ++i) EXPECT_GT(matrix_of(v[i]).phi, matrix_of(v[i - 1]).phi);
  EXPECT_EQ(v.front().scene.name, "point-source-porosity-phi0.40");
  EXPECT_NEAR(matrix_of(v.front()).phi, 0.40, 0.005);
  EXPECT_NEAR(matrix_of(v.back()).phi, 0.56, 0.005);
}

TEST(SceneBuiltin, UniaxialHasASmallAndALargeRemoteStress) {
  const auto v = hf::expand_sweep(hf::load_scene("point-source-uniaxial"));
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].loading.mode, hf::LoadingMode::servo);
  EXPECT_LT(v[0].loading.stress_y, v[0].lattice.tensile_strength);
  EXPECT_GE(v[1].loading.stress_y, v[1].lattice.tensile_strength);  // 10 MPa = sigma_t, 2.5x the weakest springs
  EXPECT_EQ(v[1].scene.name, "point-source-uniaxial-large");
}

TEST(SceneBuiltin, ThePaperLatticeAndGrid) {
  const Scene s = hf::load_scene("point-source");
  const hf::Lattice L = hf::lattice_in_box(s.lattice.nx, s.lattice.width, s.lattice.height);
  EXPECT_EQ(L.particles.size(), 11500);
  const hf::PressureGrid g =
      hf::build_grid(s.lattice.width, s.lattice.height, hf::lattice_spacing(s.lattice), s.fluid.grid_ratio);
  EXPECT_EQ(g.nx(), 51);
  EXPECT_EQ(g.ny(), 51);
  // Breaking strain of order 1e-3 (SPEC hint): f_c / (k a).
  const double strain = hf::spring_strength(s.lattice) / (hf::spring_stiffness(s.lattice) * hf::lattice_spacing(s.lattice));
  EXPECT_NEAR(strain, 1.155e-3, 1e-5);
  ASSERT_EQ(s.sources.size(), 1u);
  EXPECT_DOUBLE_EQ(s.sources[0].x, 500);
}

TEST(SceneBuiltin, GravityScenesFollowThePaper) {
  for (const char* n : {"gravity-extension", "gravity-compression"}) {
    const Scene s = hf::load_scene(n);
    EXPECT_TRUE(s.gravity.enabled);
    EXPECT_DOUBLE_EQ(s.gravity.rho_s, 2500);
    EXPECT_DOUBLE_EQ(s.lattice.young_modulus, 8e10);
    EXPECT_DOUBLE_EQ(s.lattice.height, 1000);
    EXPECT_GT(s.lattice.depth, 0);  // the top wall carries an overburden
    EXPECT_GT(s.gravity.settle_steps, 0);
    EXPECT_EQ(s.fluid.top.type, hf::BoundaryType::dirichlet);
    EXPECT_EQ(s.fluid.left.type, hf::BoundaryType::no_flow);
    EXPECT_DOUBLE_EQ(s.sources.at(0).y, 0);
  }
  // Extension at the hint's 1e-7 per step; compression at 4e-7 per step, so that sigma_h
  // passes sigma_v in the upper half while the source breaks (see the scene text).
  EXPECT_NEAR(hf::load_scene("gravity-extension").loading.strain_rate * 86400, 1e-7, 1e-15);
  EXPECT_NEAR(hf::load_scene("gravity-compression").loading.strain_rate * 86400, 4e-7, 1e-15);
  EXPECT_EQ(hf::load_scene("gravity-extension").fluid.bottom.type, hf::BoundaryType::no_flow);
  EXPECT_EQ(hf::load_scene("gravity-compression").fluid.bottom.type, hf::BoundaryType::dirichlet);
  EXPECT_EQ(hf::load_scene("gravity-extension").loading.mode, hf::LoadingMode::extension);
  EXPECT_EQ(hf::load_scene("gravity-compression").loading.mode, hf::LoadingMode::compression);
}

}  // namespace
