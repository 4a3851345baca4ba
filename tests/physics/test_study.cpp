// `hydrofrac study` (core/src/study.cpp): the exact-solution groups measure what they claim
// (elastic: E_2D = 2k/sqrt(3) and nu_2D = 1/3 of a squeezed block; lithostatic:
// sigma_v = rho_eff g z and sigma_h / sigma_v = 1/3 of a gravity column), their errors fall
// with the relaxation tolerance, and the coupled rows carry the `hydrofrac analyze`
// statistics of their run and of the reference run, in study.csv and study.md.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "hydrofrac/core/fracture_stats.hpp"
#include "hydrofrac/core/scene/scene_io.hpp"
#include "hydrofrac/core/simulation.hpp"
#include "hydrofrac/core/study.hpp"

namespace {

using namespace hf;
namespace fs = std::filesystem;

const StudyRow& find_row(const std::vector<StudyRow>& rows, const std::string& group,
                         const std::string& knob, const std::string& setting) {
  for (const auto& r : rows)
    if (r.group == group && r.knob == knob && r.setting == setting) return r;
  ADD_FAILURE() << "no row " << group << " / " << knob << " / " << setting;
  static const StudyRow none;
  return none;
}

fs::path fresh_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() /
                 ("hydrofrac_study_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

// study.csv as a header-to-cell map per row (the error_measure cell is quoted, comma-free).
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::string cell;
    bool quoted = false;
    for (char c : l) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) cells.push_back(cell), cell.clear();
      else cell += c;
    }
    cells.push_back(cell);
    return cells;
  };
  std::getline(in, line);
  const auto header = split(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const auto cells = split(line);
    EXPECT_EQ(cells.size(), header.size()) << line;
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < header.size() && c < cells.size(); ++c) row[header[c]] = cells[c];
    rows.push_back(row);
  }
  return rows;
}

TEST(Study, ElasticAndLithostaticGroupsMeetTheExactSolutions) {
  StudyOptions o;
  o.quick = true;
  o.groups = {"elastic", "lithostatic"};
  const auto rows = run_study(o);
  ASSERT_EQ(rows.size(), 16u) << "2 schemes x 4 tolerances x 2 groups";
  for (const char* scheme : {"cg", "sor"}) {
    const StudyRow& tight = find_row(rows, "elastic", scheme, "1e-10");
    const StudyRow& loose = find_row(rows, "elastic", scheme, "1e-06");
    std::printf("elastic %s: E error %.2e (1e-6: %.2e), nu error %.2e, %g force evals\n", scheme,
                tight.young_error, loose.young_error, tight.poisson_error,
                tight.force_evaluations);
    EXPECT_LT(tight.young_error, 1e-3) << scheme;
    EXPECT_LT(tight.poisson_error, 1e-2) << scheme;
    EXPECT_EQ(tight.error, tight.young_error);
    EXPECT_GT(loose.young_error, tight.young_error) << "a loose tolerance costs accuracy";
    EXPECT_GT(tight.force_evaluations, loose.force_evaluations);

    const StudyRow& col = find_row(rows, "lithostatic", scheme, "1e-10");
    const StudyRow& unrelaxed = find_row(rows, "lithostatic", scheme, "1e-04");
    std::printf("lithostatic %s: sigma_v error %.2e, ratio error %.2e (1e-4: %.2e), %g force evals\n",
                scheme, col.sigma_v_error, col.stress_ratio_error, unrelaxed.sigma_v_error,
                col.force_evaluations);
    EXPECT_LT(col.sigma_v_error, 0.03) << scheme;
    EXPECT_LT(col.stress_ratio_error, 0.03) << scheme;
    EXPECT_GT(unrelaxed.sigma_v_error, 0.5)
        << "1e-4 k a is above a particle's buoyant weight: the column stays unloaded";
  }
}

TEST(Study, CoupledRowsCarryTheAnalyzeStatisticsOfTheReference) {
  StudyOptions o;
  o.quick = true;
  o.groups = {"coupled"};
  o.nx = 20;
  o.steps = 300;
  const auto rows = run_study(o);
  ASSERT_GE(rows.size(), 8u);
  const StudyRow& ref = rows.front();
  ASSERT_EQ(ref.knob, "reference");

  // The reference run recomputed here: the same scene at the study's tightest settings.
  Scene sc = load_scene("point-source");
  sc.lattice.nx = o.nx;
  sc.time.steps = o.steps;
  sc.relaxation.scheme = RelaxationScheme::cg;
  sc.relaxation.tolerance = 1e-8;
  sc.breaking.mode = BreakingMode::single;
  sc.fluid.substeps = 1;
  sc.fluid.coefficients = CoefficientUpdate::lagged;
  Simulation sim(sc);
  for (std::int64_t n = 0; n < sc.time.steps; ++n) sim.step();
  const auto [xs, ys] = sim.source_position();
  const FractureStats want = fracture_stats(sim.particles(), sim.bonds(), xs, ys, sim.breaks_per_step());
  ASSERT_GT(want.broken, 0) << "the test scene must fracture";
  EXPECT_EQ(ref.stats.broken, want.broken);
  EXPECT_EQ(ref.stats.anisotropy, want.anisotropy);
  EXPECT_EQ(ref.stats.episodes, want.episodes);
  EXPECT_EQ(ref.stats.clusters, want.clusters);
  EXPECT_EQ(ref.stats.width, want.width);
  bool some_differ = false;
  for (const auto& r : rows) {
    EXPECT_EQ(r.stats_ref.anisotropy, want.anisotropy) << r.knob << " " << r.setting;
    EXPECT_EQ(r.stats_ref.episodes, want.episodes) << r.knob << " " << r.setting;
    EXPECT_EQ(r.stats_ref.clusters, want.clusters) << r.knob << " " << r.setting;
    EXPECT_EQ(r.stats.broken, r.broken) << "each row's statistics are of its own run";
    some_differ = some_differ || r.stats.anisotropy != want.anisotropy;
  }
  EXPECT_TRUE(some_differ) << "the knobs change the pattern (e.g. batch breaking)";

  const fs::path dir = fresh_dir("coupled");
  const std::string md = write_study(dir, rows);
  EXPECT_NE(md.find("fracture statistics"), std::string::npos);
  EXPECT_NE(md.find("Float vs double: not a knob"), std::string::npos);
  const auto csv = read_csv(dir / "study.csv");
  ASSERT_EQ(csv.size(), rows.size());
  for (const char* col : {"anisotropy", "anisotropy_ref", "principal_deg", "principal_deg_ref",
                          "extent_x_m", "extent_x_ref_m", "extent_y_m", "extent_y_ref_m",
                          "episodes", "episodes_ref", "clusters", "clusters_ref"})
    ASSERT_TRUE(csv.front().count(col)) << "study.csv has no column " << col;
  const auto& r0 = csv.front();
  EXPECT_EQ(r0.at("knob"), "reference");
  for (const char* stat : {"anisotropy", "principal_deg", "extent_x", "extent_y", "episodes", "clusters"}) {
    const std::string name = stat, unit = name.rfind("extent", 0) == 0 ? "_m" : "";
    EXPECT_EQ(r0.at(name + unit), r0.at(name + "_ref" + unit)) << name;
  }
  EXPECT_EQ(std::stod(r0.at("episodes")), want.episodes);
  EXPECT_EQ(std::stod(r0.at("clusters")), want.clusters);
  EXPECT_NEAR(std::stod(r0.at("anisotropy")), want.anisotropy, 1e-5);
  fs::remove_all(dir);
}

}  // namespace
