// point-source-uniaxial (the paper's Appendix B, Fig. II), the real two-member sweep: under
// the large remote vertical stress the cracks line up with the stress axis (within 15
// degrees, strongly anisotropic); under the small one the source region branches first.
// In tests/long (label long, not in the default run): ~2 min. Both members run 180 steps
// (the small one jacks open at step 186, see the scene text). Measured on 17 Dec 2026:
// large stress: shape direction 94.6 deg, shape anisotropy 0.92, 294 m tall, 95 m wide;
// small stress: crack anisotropy 0.05, 475 x 459 m.
#include <algorithm>
#include <cmath>

#include "scenes/scene_run.hpp"

using namespace scene_test;

namespace {

struct Member {
  fs::path dir;
  double stress = 0;
  std::string json;
  Csv events;
};

// Smallest angle between two axial directions in degrees.
double axial_difference(double a, double b) {
  double d = std::fmod(std::fabs(a - b), 180.0);
  return std::min(d, 180.0 - d);
}

// Orientation anisotropy (l1 - l2) / (l1 + l2) of the first n crack angles of `events`.
double early_anisotropy(const Csv& events, std::size_t n) {
  const auto ang = events.col("angle_deg");
  n = std::min(n, ang.size());
  double xx = 0, yy = 0, xy = 0;
  for (std::size_t e = 0; e < n; ++e) {
    const double t = ang[e] * 3.14159265358979 / 180;
    xx += std::cos(t) * std::cos(t), yy += std::sin(t) * std::sin(t), xy += std::cos(t) * std::sin(t);
  }
  const double tr = xx + yy, det = xx * yy - xy * xy;
  const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
  return tr > 0 ? 2 * disc / tr : 0;
}

}  // namespace

TEST(PointSourceUniaxialScene, LargeStressAlignsCracksSmallStressBranchesAtTheSource) {
  const fs::path dir = run_root() / "point-source-uniaxial";
  ASSERT_EQ(run_scene("point-source-uniaxial", dir, "--no-images"), 0)
      << "see " << dir.string() << ".log";
  std::vector<Member> m;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!fs::exists(e.path() / "checkpoint.h5")) continue;
    Member x;
    x.dir = e.path();
    x.stress = toml_number(e.path() / "scene.toml", "stress_y");
    x.json = analyze(e.path());
    x.events = read_csv(e.path() / "events.csv");
    m.push_back(x);
  }
  ASSERT_EQ(m.size(), 2u);
  std::sort(m.begin(), m.end(), [](const Member& a, const Member& b) { return a.stress < b.stress; });
  const Member& small = m[0];
  const Member& large = m[1];
  ASSERT_GT(large.stress, small.stress);
  ASSERT_GE(json_number(small.json, "broken_springs"), 20) << small.json;
  ASSERT_GE(json_number(large.json, "broken_springs"), 20) << large.json;

  // Large: the crack set is elongated along the stress axis (vertical, 90 degrees) within
  // 15 degrees, strongly anisotropic, and passes through the source.
  EXPECT_LT(axial_difference(json_number(large.json, "shape_direction_deg"), 90), 15) << large.json;
  EXPECT_GT(json_number(large.json, "shape_anisotropy"), 0.6) << large.json;
  EXPECT_GT(json_number(large.json, "height"), 2 * json_number(large.json, "width")) << large.json;
  // Small: the first cracks around the source branch in several directions (not yet
  // aligned), and the final set is less anisotropic than under the large stress.
  const auto sx = small.events.col("x"), sy = small.events.col("y");
  ASSERT_GE(sx.size(), 20u);
  for (std::size_t e = 0; e < 3; ++e) EXPECT_LT(std::hypot(sx[e] - 500, sy[e] - 500), 40);
  EXPECT_LT(early_anisotropy(small.events, 20), 0.5);
  EXPECT_LT(json_number(small.json, "shape_anisotropy"), json_number(large.json, "shape_anisotropy"));
  EXPECT_LT(early_anisotropy(small.events, 20), early_anisotropy(large.events, 20));
}
