// point-source-pure-shear (the paper's Appendix C, Fig. III), the real program: extension
// fractures at the source (parallel to the shortening axis, vertical) link up with
// inclined shear fractures that run out towards the box edges.
#include <algorithm>
#include <cmath>

#include "hydrofrac/core/fracture_stats.hpp"
#include "scene_run.hpp"

using namespace scene_test;

namespace {

constexpr double kPi = 3.14159265358979;

}  // namespace

// The scene starts the rock under a 15 MPa effective confinement (core/src/scene_builtin.cpp
// says why): measured at step 400, the first 30 cracks make a vertical extension fracture
// at the source (88.2 / 89.0 deg, seeds 1 / 2) and the cracks beyond 250 m lie 30.7 / 32.8
// degrees off the vertical seen from the source, 99-100 % of them vertical cracks arrayed
// en echelon along inclined bands, 91 / 95 % of them linked to the source's crack. Without
// the confinement the far cracks lay 14-15 degrees off vertical (one straight extension
// fracture), which fails here.
TEST(PointSourcePureShearScene, ExtensionFracturesAtSourceLinkToInclinedShearFractures) {
  const fs::path dir = run_root() / "point-source-pure-shear";
  ASSERT_EQ(run_scene("point-source-pure-shear", dir, "--no-images"), 0)
      << "see " << dir.string() << ".log";
  const std::string json = analyze(dir);
  const Csv ev = read_csv(dir / "events.csv");
  const auto x = ev.col("x"), y = ev.col("y"), angle = ev.col("angle_deg");
  ASSERT_GE(x.size(), 100u) << json;
  // Fracturing starts at the source.
  for (std::size_t e = 0; e < 3; ++e) EXPECT_LT(std::hypot(x[e] - 500, y[e] - 500), 40) << e;
  // The fracture the source opens first (its first 30 cracks, all within ~120 m) is an
  // extension fracture along the shortening (vertical) axis: elongated within 15 degrees of
  // vertical. Fig. III is a time series: the extension fracture comes first and the shear
  // fractures later grow from it, some back across the source region; a fixed radius around
  // the source over the whole run would mix the two (seed 2's band crosses the source, and
  // the cracks within 150 m then lie 18 degrees off vertical), so the check reads the first
  // cracks, not a region.
  const std::vector<double> sx(x.begin(), x.begin() + 30), sy(y.begin(), y.begin() + 30);
  const hf::PointSetAxis first = hf::point_set_axis(sx, sy);
  EXPECT_LT(std::fabs(first.direction_deg - 90), 15) << first.direction_deg;
  EXPECT_GT(first.anisotropy, 0.5);
  // Far from the source (r > 250 m) the fractures run out towards the box edges (reach
  // >= 0.3 W) along inclined (shear) directions: seen from the source, the far cracks lie
  // on average 20-50 degrees away from the vertical axis (Coulomb shear at ~30 degrees to
  // the shortening axis), not along it (a straight extension fracture: 14-15) and not
  // spread in every direction (isotropic branching: 45 on average, and then no vertical
  // extension fracture first).
  std::vector<double> fx, fy, fangle;
  for (std::size_t e = 0; e < x.size(); ++e)
    if (std::hypot(x[e] - 500, y[e] - 500) > 250)
      fx.push_back(x[e]), fy.push_back(y[e]), fangle.push_back(angle[e]);
  ASSERT_GE(fx.size(), 50u) << json;
  double mean_incl = 0, vertical = 0;
  for (std::size_t k = 0; k < fx.size(); ++k) {
    const double a = std::atan2(std::fabs(fx[k] - 500), std::fabs(fy[k] - 500)) * 180 / kPi;
    mean_incl += a / fx.size();
    // A broken horizontal spring (angle 0 or 180) is a vertical crack.
    const double s = std::fmod(std::fabs(fangle[k]), 180.0);
    if (std::min(s, 180 - s) < 15) vertical += 1.0 / fx.size();
  }
  EXPECT_GT(mean_incl, 20) << mean_incl;
  EXPECT_LT(mean_incl, 50) << mean_incl;
  // Shear failure in a lattice whose springs break only in tension: the far bands are
  // arrays of vertical tensile cracks (opening against the least compressive stress), the
  // en echelon form of a shear fracture, not cracks that follow the band's own direction.
  EXPECT_GT(vertical, 0.8) << vertical;
  EXPECT_GT(std::max(json_number(json, "x"), json_number(json, "y")), 300) << json;
  // The far fractures are linked to the source: joining cracks closer than 2a = 20 m (the
  // step between neighbouring cracks of an en echelon band), the group of the first crack
  // holds at least 80 % of the far cracks (measured 91 and 95 %, seeds 1 and 2). Clusters of
  // broken springs (analyze's largest_cluster) do not measure this here: the bands are
  // arrays of separate short cracks, not one connected crack (seed 2's largest is 10
  // springs), as shear fractures made of tensile cracks are in rock.
  std::vector<std::size_t> parent(x.size());
  for (std::size_t e = 0; e < x.size(); ++e) parent[e] = e;
  auto root = [&](std::size_t e) {
    while (parent[e] != e) e = parent[e] = parent[parent[e]];
    return e;
  };
  for (std::size_t e = 0; e < x.size(); ++e)
    for (std::size_t f = e + 1; f < x.size(); ++f)
      if (std::hypot(x[e] - x[f], y[e] - y[f]) < 20) parent[root(e)] = root(f);
  double linked = 0, far_count = 0;
  for (std::size_t e = 0; e < x.size(); ++e)
    if (std::hypot(x[e] - 500, y[e] - 500) > 250) {
      far_count += 1;
      linked += root(e) == root(0);
    }
  EXPECT_GT(linked / far_count, 0.8) << linked << " of " << far_count;
}
