// Scene files: defaults, typed reading, and every class of refusal with its file:line:col,
// key and suggestion.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "hydrofrac/core/scene/scene_io.hpp"

namespace {

using hf::Scene;
using hf::SceneDiagnostic;
using hf::SceneError;

// The diagnostics of a text that must be refused.
std::vector<SceneDiagnostic> refuse(const std::string& text, const std::string& file = "t.toml") {
  try {
    (void)hf::parse_scene_string(text, file);
  } catch (const SceneError& e) {
    EXPECT_FALSE(e.diagnostics().empty());
    return e.diagnostics();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return {};
}

// Exactly one diagnostic, at line:col, for key, whose message contains `part`.
void expect_one(const std::string& text, int line, int col, const std::string& key,
                const std::string& part) {
  const auto d = refuse(text);
  ASSERT_EQ(d.size(), 1u) << (d.empty() ? "" : d[0].text() + (d.size() > 1 ? "\n" + d[1].text() : ""));
  EXPECT_EQ(d[0].file, "t.toml");
  EXPECT_EQ(d[0].line, line) << d[0].text();
  EXPECT_EQ(d[0].column, col) << d[0].text();
  EXPECT_EQ(d[0].key, key) << d[0].text();
  EXPECT_NE(d[0].message.find(part), std::string::npos) << d[0].text();
}

TEST(SceneParse, EmptyFileIsTheDefaultScene) {
  const Scene s = hf::parse_scene_string("", "empty");
  EXPECT_EQ(s, Scene{});
  EXPECT_EQ(s.lattice.nx, 100);
  EXPECT_DOUBLE_EQ(s.lattice.disorder_spread, 0.6);
  EXPECT_DOUBLE_EQ(s.relaxation.omega, 1.1);
  EXPECT_FALSE(s.fluid.enabled);
  EXPECT_FALSE(s.gravity.enabled);
  EXPECT_TRUE(s.relaxation.enabled);
  EXPECT_EQ(s.output.fields, hf::output_field_names());
}

TEST(SceneParse, SectionPresenceSwitchesPhysicsOn) {
  const Scene s = hf::parse_scene_string("[fluid]\n[gravity]\n");
  EXPECT_TRUE(s.fluid.enabled);
  EXPECT_TRUE(s.gravity.enabled);
  EXPECT_DOUBLE_EQ(s.fluid.mu, 1e-3);
  EXPECT_DOUBLE_EQ(s.fluid.beta, 4.5e-10);
  EXPECT_DOUBLE_EQ(s.fluid.area_factor, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.fluid.solid_fraction_cutoff, 0.15);
  EXPECT_DOUBLE_EQ(s.fluid.grid_ratio, 2.0);
  const Scene off = hf::parse_scene_string("[fluid]\nenabled = false\n");
  EXPECT_FALSE(off.fluid.enabled);
}

TEST(SceneParse, ReadsValuesAndEnums) {
  const Scene s = hf::parse_scene_string(R"(
[lattice]
nx = 50
width = 2000          # an integer where a float is expected is fine
disorder = "normal"
disorder_sigma = 0.1
[relaxation]
scheme = "cg"
[breaking]
mode = "batch"
[fluid]
operator = "node-K"
integrator = "be"
coefficients = "extrapolated"
[fluid.left]
type = "dirichlet"
value = 5
ramp_rate = -0.5
[[source]]
kind = "volume-rate"
x = 100
y = 200.5
rate = 1e-4
max = inf
[[source]]
x = 1
y = 2
[[layer]]
y_min = 10
y_max = 20
permeability_factor = 1e-3
[loading]
mode = "velocity"
velocity_left = 1e-9
[output]
images = [1, 5, 10]
fields = ["stress", "pressure"]
)");
  EXPECT_EQ(s.lattice.nx, 50);
  EXPECT_DOUBLE_EQ(s.lattice.width, 2000);
  EXPECT_EQ(s.lattice.disorder, hf::DisorderKind::normal);
  EXPECT_EQ(s.relaxation.scheme, hf::RelaxationScheme::cg);
  EXPECT_EQ(s.breaking.mode, hf::BreakingMode::batch);
  EXPECT_EQ(s.fluid.op, hf::PressureOperator::node_k);
  EXPECT_EQ(s.fluid.integrator, hf::PressureIntegrator::backward_euler);
  EXPECT_EQ(s.fluid.coefficients, hf::CoefficientUpdate::extrapolated);
  EXPECT_EQ(s.fluid.left.type, hf::BoundaryType::dirichlet);
  EXPECT_DOUBLE_EQ(s.fluid.left.value, 5);
  EXPECT_DOUBLE_EQ(s.fluid.left.ramp_rate, -0.5);
  EXPECT_EQ(s.fluid.right.type, hf::BoundaryType::no_flow);
  ASSERT_EQ(s.sources.size(), 2u);
  EXPECT_EQ(s.sources[0].kind, hf::SourceKind::volume_rate);
  EXPECT_TRUE(std::isinf(s.sources[0].max));
  EXPECT_EQ(s.sources[1].kind, hf::SourceKind::pressure_rate);
  ASSERT_EQ(s.layers.size(), 1u);
  EXPECT_DOUBLE_EQ(s.layers[0].permeability_factor, 1e-3);
  EXPECT_EQ(s.loading.mode, hf::LoadingMode::velocity);
  EXPECT_EQ(s.output.images, (std::vector<std::int64_t>{1, 5, 10}));
  EXPECT_EQ(s.output.fields, (std::vector<std::string>{"stress", "pressure"}));
  EXPECT_EQ(hf::to_string(s.loading.mode), "velocity");
  EXPECT_EQ(hf::to_string(hf::PressureOperator::node_k), "node-K");
  EXPECT_EQ(hf::to_string(hf::LoadingMode::pure_shear), "pure-shear");
  EXPECT_EQ(s.lattice.orientation, hf::LatticeOrientation::rows);  // the default
}

// [lattice] orientation: "rows" (the default, the paper's) or "columns"; printed and parsed
// back identically.
TEST(SceneParse, LatticeOrientationRoundTrips) {
  const Scene s = hf::parse_scene_string("[lattice]\norientation = \"columns\"\n");
  EXPECT_EQ(s.lattice.orientation, hf::LatticeOrientation::columns);
  EXPECT_EQ(hf::to_string(s.lattice.orientation), "columns");
  const std::string text = hf::scene_to_toml(s);
  EXPECT_NE(text.find("orientation = \"columns\""), std::string::npos) << text;
  EXPECT_TRUE(hf::parse_scene_string(text) == s);
  const Scene d = hf::parse_scene_string("");
  EXPECT_NE(hf::scene_to_toml(d).find("orientation = \"rows\""), std::string::npos);
  EXPECT_TRUE(hf::parse_scene_string(hf::scene_to_toml(d)) == d);
}

TEST(SceneErrors, UnknownKeySuggestsTheNearest) {
  expect_one("[lattice]\nnx = 10\nyoungs_modulus = 1e10\n", 3, 1, "lattice.youngs_modulus",
             "unknown key; did you mean 'lattice.young_modulus'?");
  const auto d = refuse("[lattice]\nyoungs_modulus = 1e10\n");
  EXPECT_EQ(d[0].text(),
            "t.toml:2:1: key 'lattice.youngs_modulus': unknown key; did you mean "
            "'lattice.young_modulus'?");
}

TEST(SceneErrors, UnknownSectionSuggestsTheNearest) {
  expect_one("[scene]\nname = \"x\"\n[latice]\nnx = 10\n", 3, 2, "latice",
             "unknown section; did you mean 'lattice'?");
  expect_one("[[sources]]\nx = 1\n", 1, 3, "sources", "did you mean 'source'?");
}

TEST(SceneErrors, KeyOfAnotherSectionPointsThere) {
  expect_one("[lattice]\nmu = 1e-3\n", 2, 1, "lattice.mu", "did you mean 'fluid.mu'?");
  expect_one("nx = 100\n", 1, 1, "nx", "did you mean 'lattice.nx'?");
  expect_one("[fluid.bottom]\ntyp = \"dirichlet\"\n", 2, 1, "fluid.bottom.typ",
             "did you mean 'fluid.bottom.type'?");
}

TEST(SceneErrors, WrongTypes) {
  expect_one("[lattice]\nwidth = \"big\"\n", 2, 9, "lattice.width",
             "expected a number, got a string");
  expect_one("[lattice]\nnx = 100.0\n", 2, 6, "lattice.nx",
             "expected an integer, got a floating-point number");
  expect_one("[breaking]\nenabled = 1\n", 2, 11, "breaking.enabled",
             "expected true or false, got an integer");
  expect_one("[lattice]\ndisorder = 0.6\n", 2, 12, "lattice.disorder",
             "expected a string, got a floating-point number");
  expect_one("lattice = 3\n", 1, 11, "lattice", "expected a section [lattice]");
  expect_one("[source]\nx = 1\n", 1, 1, "source", "write each one as [[source]]");
  expect_one("[output]\nimages = [1, 2.5]\n", 2, 14, "output.images[1]", "expected an integer");
  expect_one("[fluid]\nbottom = 3\n", 2, 10, "fluid.bottom", "expected a table");
}

TEST(SceneErrors, OutOfRange) {
  expect_one("[lattice]\nyoung_modulus = -1e10\n", 2, 17, "lattice.young_modulus",
             "must be > 0, got -1e10");
  expect_one("[relaxation]\ntolerance = 0\n", 2, 13, "relaxation.tolerance",
             "must be in (0, 1), got 0.0");
  expect_one("[lattice]\ndisorder_spread = 1.0\n", 2, 19, "lattice.disorder_spread",
             "must be in [0, 1), got 1.0");
  expect_one("[fluid]\ngrid_ratio = 0.5\n", 2, 14, "fluid.grid_ratio", "must be >= 1, got 0.5");
  expect_one("[lattice]\nnx = 1\n", 2, 6, "lattice.nx", "must be in [2, 100000], got 1");
  expect_one("[lattice]\nwidth = nan\n", 2, 9, "lattice.width", "must be a number, got nan");
  expect_one("[lattice]\nwidth = inf\n", 2, 9, "lattice.width", "must be finite");
  expect_one("[time]\ndt = 0.0\n", 2, 6, "time.dt", "must be > 0");
  expect_one("[time]\ndt = -86400\n", 2, 6, "time.dt", "must be > 0");
  expect_one("[relaxation]\nomega = 2\n", 2, 9, "relaxation.omega", "in (0, 2)");
}

TEST(SceneErrors, UnknownEnumValueListsTheAllowedOnes) {
  expect_one("[relaxation]\nscheme = \"sorr\"\n", 2, 10, "relaxation.scheme",
             "unknown value \"sorr\"; allowed: 'sor' or 'cg'; did you mean 'sor'?");
  expect_one("[loading]\nmode = \"pure_shear\"\n", 2, 8, "loading.mode", "did you mean 'pure-shear'?");
  expect_one("[lattice]\nnx = 50\norientation = \"column\"\n", 3, 15, "lattice.orientation",
             "unknown value \"column\"; allowed: 'rows' or 'columns'; did you mean 'columns'?");
  expect_one("[fluid]\nintegrator = \"adi\"\n", 2, 14, "fluid.integrator",
             "allowed: 'pr', 'be' or 'rannacher'");
  expect_one("[output]\nfields = [\"stress\", \"stres\"]\n", 2, 21, "output.fields[1]",
             "did you mean 'stress'?");
  expect_one("[output]\nfields = [\"stress\", \"stress\"]\n", 2, 21, "output.fields[1]",
             "listed twice");
}

TEST(SceneErrors, CrossFieldChecks) {
  expect_one("[fluid]\n[[source]]\nx = 500\ny = 1200\n", 4, 1, "source[0].y",
             "outside the box [0, 1000.0 m]");
  expect_one("[[source]]\nx = -1\ny = 10\n", 2, 1, "source[0].x", "outside the box");
  expect_one("[[layer]]\ny_min = 100\ny_max = 1500\n", 3, 1, "layer[0].y_max", "outside the box");
  expect_one("[[layer]]\ny_min = 300\ny_max = 200\n", 3, 1, "layer[0].y_max",
             "greater than y_min");
  expect_one("[fluid]\ngrid_ratio = 1000\n", 2, 1, "fluid.grid_ratio", "fewer than 2 x 2 nodes");
  expect_one("[lattice]\nnx = 10\nheight = 5\n", 3, 1, "lattice.height", "fewer than 2 rows");
  expect_one("[fluid.top]\nvalue = 5\n", 2, 1, "fluid.top.value", "only used with type = 'dirichlet'");
  expect_one("[loading]\nmode = \"servo\"\n", 2, 1, "loading.mode", "needs stress_x > 0 or stress_y > 0");
  expect_one("[loading]\nmode = \"extension\"\n", 1, 1, "loading.strain_rate",
             "needs strain_rate > 0");
  expect_one("[loading]\nstress_y = 1e6\n", 2, 1, "loading.stress_y", "only used with mode = 'servo'");
}

TEST(SceneErrors, SyntaxErrorsHaveAPosition) {
  auto d = refuse("[lattice]\nnx = 100\nwidth = = 3\n");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].line, 3);
  EXPECT_GT(d[0].column, 0);
  EXPECT_NE(d[0].message.find("TOML syntax error"), std::string::npos);
  d = refuse("[lattice]\nnx = 100\nnx = 50\n");  // a duplicated key
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].line, 3);
  d = refuse("[lattice\n");
  EXPECT_EQ(d[0].line, 1);
}

TEST(SceneErrors, AllErrorsAreCollectedInFileOrder) {
  const auto d = refuse(
      "[time]\ndt = -1\n[lattice]\nyoung_modulus = \"x\"\ntensile = 1e7\n[relaxation]\n"
      "scheme = \"fast\"\n");
  ASSERT_EQ(d.size(), 4u);
  EXPECT_EQ(d[0].key, "time.dt");
  EXPECT_EQ(d[1].key, "lattice.young_modulus");
  EXPECT_EQ(d[2].key, "lattice.tensile");
  EXPECT_NE(d[2].message.find("did you mean 'lattice.tensile_strength'?"), std::string::npos);
  EXPECT_EQ(d[3].key, "relaxation.scheme");
  for (std::size_t i = 1; i < d.size(); ++i) EXPECT_LT(d[i - 1].line, d[i].line);
  try {
    (void)hf::parse_scene_string("[time]\ndt = -1\n[lattice]\nnx = 1\n", "f.toml");
  } catch (const SceneError& e) {
    EXPECT_STREQ(e.what(),
                 "f.toml:2:6: key 'time.dt': must be > 0, got -1.0\n"
                 "f.toml:4:6: key 'lattice.nx': must be in [2, 100000], got 1");
  }
}

TEST(SceneErrors, CrossFieldChecksRunBesideKeyErrorsButNotOnRefusedKeys) {
  // The servo check is independent of the bad dt, so both are reported.
  auto d = refuse("[time]\ndt = 0\n[loading]\nmode = \"servo\"\n");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].key, "time.dt");
  EXPECT_EQ(d[1].key, "loading.mode");
  // A refused width is not replaced by its default to judge the source against.
  d = refuse("[lattice]\nwidth = \"2 km\"\n[[source]]\nx = 1500\ny = 10\n");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].key, "lattice.width");
}

TEST(SceneErrors, SweepKeysAndValuesAreChecked) {
  expect_one("[sweep]\nkey = \"lattice.young_moduls\"\nvalues = [1e9]\n", 2, 1, "sweep.key",
             "did you mean 'lattice.young_modulus'?");
  expect_one("[sweep]\nkey = \"scene.name\"\nvalues = [\"a\"]\n", 2, 1, "sweep.key",
             "not a key that a sweep can vary");
  // The value is checked with the key's own rule, and located at the value.
  expect_one("[sweep]\nkey = \"lattice.young_modulus\"\nvalues = [1e9,\n  -5.0]\n", 4, 3,
             "lattice.young_modulus", "sweep value 1: must be > 0");
  // And each variant must be a valid scene (here the source leaves the box).
  expect_one("[fluid]\n[[source]]\nx = 900\ny = 10\n[sweep]\nkey = \"lattice.width\"\n"
             "values = [1000, 800]\n",
             3, 1, "source[0].x", "sweep value 1: source at x = 900.0 m is outside");
  expect_one("[sweep]\nkey = \"lattice.nx\"\nvalues = [10, 20]\nlabels = [\"a\"]\n", 4, 1,
             "sweep.labels", "one label per value");
}

TEST(SceneSweep, VariantsSetTheKeyAndTheName) {
  const Scene s = hf::parse_scene_string(
      "[scene]\nname = \"base\"\n[sweep]\nkey = \"fluid.bottom.value\"\nvalues = [1, 2.5]\n");
  ASSERT_EQ(hf::sweep_size(s), 2u);
  const auto v = hf::expand_sweep(s);
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].scene.name, "base-0");
  EXPECT_DOUBLE_EQ(v[0].fluid.bottom.value, 1.0);
  EXPECT_DOUBLE_EQ(v[1].fluid.bottom.value, 2.5);
  EXPECT_TRUE(v[1].sweep.key.empty());
  EXPECT_THROW((void)hf::sweep_variant(s, 2), std::out_of_range);
  EXPECT_EQ(hf::expand_sweep(Scene{}).size(), 1u);
}

TEST(SceneFiles, FilesAndNames) {
  const auto dir = std::filesystem::temp_directory_path() / "hydrofrac_scene_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / "mine.toml";
  {
    std::ofstream(path) << "[lattice]\nnx = 20\n[time]\nsteps = 3\n";
  }
  const Scene s = hf::parse_scene_file(path);
  EXPECT_EQ(s.lattice.nx, 20);
  EXPECT_EQ(hf::load_scene(path.string()), s);
  {
    std::ofstream(path) << "[lattice]\nnx = -3\n";
  }
  try {
    (void)hf::load_scene(path.string());
    ADD_FAILURE();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.diagnostics().at(0).file, path.string());
    EXPECT_EQ(e.diagnostics().at(0).line, 2);
  }
  std::filesystem::remove_all(dir);
  EXPECT_THROW((void)hf::parse_scene_file(path), SceneError);
  EXPECT_THROW((void)hf::load_scene(path.string()), SceneError);
  try {
    (void)hf::load_scene("point-sorce");
    ADD_FAILURE();
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'point-source'?"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(hf::load_scene("seepage").scene.name, "seepage");
  EXPECT_THROW((void)hf::builtin_scene_text("nope"), SceneError);
}

TEST(SceneFiles, ParsingWritesNothing) {
  const auto dir = std::filesystem::temp_directory_path() / "hydrofrac_scene_nowrite";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto good = dir / "good.toml", bad = dir / "bad.toml";
  std::ofstream(good) << hf::builtin_scene_text("point-source");
  std::ofstream(bad) << "[lattice]\nnx = 0\n";
  const auto t_good = std::filesystem::last_write_time(good);
  const auto t_bad = std::filesystem::last_write_time(bad);
  (void)hf::parse_scene_file(good);
  EXPECT_THROW((void)hf::parse_scene_file(bad), SceneError);
  EXPECT_EQ(std::filesystem::last_write_time(good), t_good);
  EXPECT_EQ(std::filesystem::last_write_time(bad), t_bad);
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 2u);
  std::filesystem::remove_all(dir);
}

TEST(SceneFiles, ValidateSceneChecksCodeBuiltScenes) {
  Scene s;
  EXPECT_NO_THROW(hf::validate_scene(s));
  s.lattice.width = -1;
  EXPECT_THROW(hf::validate_scene(s), SceneError);
  s = Scene{};
  s.sources.push_back({hf::SourceKind::pressure_rate, 5000, 10, 0, 1, 1e7});
  EXPECT_THROW(hf::validate_scene(s), SceneError);
}

TEST(SceneNames, NearestName) {
  const std::vector<std::string> c{"young_modulus", "tensile_strength", "nx", "seed"};
  EXPECT_EQ(hf::nearest_name("youngs_modulus", c), "young_modulus");
  EXPECT_EQ(hf::nearest_name("Young-Modulus", c), "young_modulus");
  EXPECT_EQ(hf::nearest_name("modulus", c), "young_modulus");
  EXPECT_EQ(hf::nearest_name("nz", c), "nx");
  EXPECT_EQ(hf::nearest_name("viscosity", c), "");
}

}  // namespace
