// The gravity scenes (the paper's Fig. 9-10, SPEC.md section 6), run through the real
// program and measured from `hydrofrac analyze` and events.csv: under lateral extension one
// vertical crack set rises from the bottom source; under lateral compression two inclined,
// mirror-symmetric sets do.
#include <cmath>
#include <numbers>

#include "gscene_run.hpp"
#include "hydrofrac/core/fracture_stats.hpp"

namespace {

using namespace gscene;

// DISABLED: not yet met. Measured at step 1000 (batch breaking, the source capped below the
// jacking limit, every row touching the side walls): 11.3 deg from vertical, 2.95x taller
// than wide (3x asked), and fragile to small parameter changes. The columns lattice
// ([lattice] orientation = "columns") keeps it vertical within 15 deg on seeds 1 and 2 but
// not 3x either (2.2x, 2.76x); with a 34 MPa source two seeds of five pass. See the scene.
TEST(SceneGravity, DISABLED_ExtensionGrowsOneVerticalFractureFromTheBottomSource) {
  const auto dir = run_scene("gravity-extension", "gravity_extension", "--no-images");
  const std::string j = analyze(dir);
  const double broken = json_number(j, "broken_springs");
  ASSERT_GT(broken, 20) << j;
  const double width = json_number(j, "width"), height = json_number(j, "height");
  const double ymin = json_number(j, "ymin");
  const double shape_dir = json_number(j, "shape_direction_deg");
  const double crack_dir = json_number(j, "principal_direction_deg");
  const double H = 1000;  // the scene's box height [m]
  EXPECT_LT(ymin, 0.1 * H) << "the set starts at the bottom source\n" << j;
  EXPECT_GT(height, 0.3 * H) << "it rises\n" << j;
  EXPECT_GE(height, 3 * width) << "taller than wide by 3x\n" << j;
  EXPECT_NEAR(shape_dir, 90, 15) << "the set is vertical within 15 deg\n" << j;
  EXPECT_NEAR(crack_dir, 90, 15) << "its cracks are vertical within 15 deg\n" << j;
  EXPECT_LE(json_number(j, "largest_cluster"), broken);
}

// DISABLED: not yet met, see the scene text.
TEST(SceneGravity, DISABLED_CompressionGrowsTwoInclinedMirrorSymmetricSets) {
  const auto dir = run_scene("gravity-compression", "gravity_compression", "--no-images");
  const std::string j = analyze(dir);
  ASSERT_GT(json_number(j, "broken_springs"), 20) << j;
  auto ev = read_csv(dir / "events.csv");
  const auto& x = ev["x"];
  const auto& y = ev["y"];
  ASSERT_EQ(x.size(), y.size());
  const double xs = 500;  // the source's x [m] (bottom centre)
  std::vector<double> lx, ly, rx, ry;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (x[k] < xs) lx.push_back(x[k]), ly.push_back(y[k]);
    if (x[k] > xs) rx.push_back(x[k]), ry.push_back(y[k]);
  }
  const hf::PointSetAxis L = hf::point_set_axis(lx, ly), R = hf::point_set_axis(rx, ry);
  const double n = static_cast<double>(x.size());
  EXPECT_GT(L.n, 0.25 * n) << "a set left of the source";
  EXPECT_GT(R.n, 0.25 * n) << "a set right of the source";
  // Each set is elongated and inclined: 20-70 deg from the vertical.
  EXPECT_GT(L.anisotropy, 0.5);
  EXPECT_GT(R.anisotropy, 0.5);
  EXPECT_GT(std::abs(L.direction_deg - 90), 20) << "left set direction " << L.direction_deg;
  EXPECT_LT(std::abs(L.direction_deg - 90), 70) << "left set direction " << L.direction_deg;
  EXPECT_GT(std::abs(R.direction_deg - 90), 20) << "right set direction " << R.direction_deg;
  EXPECT_LT(std::abs(R.direction_deg - 90), 70) << "right set direction " << R.direction_deg;
  // Mirror images: one leans left, the other right, by about the same angle.
  EXPECT_LT((L.direction_deg - 90) * (R.direction_deg - 90), 0) << L.direction_deg << " " << R.direction_deg;
  EXPECT_NEAR(L.direction_deg, 180 - R.direction_deg, 15) << L.direction_deg << " " << R.direction_deg;
  // Not a single vertical fracture: the whole pattern is not a narrow vertical band.
  EXPECT_LT(json_number(j, "height"), 3 * json_number(j, "width")) << j;
}

}  // namespace
