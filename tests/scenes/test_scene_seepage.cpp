// The seepage scenes (the paper's Fig. 5-6, SPEC.md section 6), run through the real
// program: `seepage` reaches a linear steady profile and the vertical seepage force reaches
// P0 W; `seepage-seal` drops the pressure across the seal as the series resistance of the
// grid's own permeabilities predicts, and the seal's two faces carry contrasting forces.
#include <cmath>

#include "gscene_run.hpp"

namespace {

using namespace gscene;

// Row means of a (ny x nx) grid field.
std::vector<double> row_means(const std::vector<double>& f, long nx, long ny) {
  std::vector<double> m(static_cast<std::size_t>(ny), 0.0);
  for (long j = 0; j < ny; ++j) {
    for (long i = 0; i < nx; ++i) m[j] += f[j * nx + i];
    m[j] /= nx;
  }
  return m;
}

// Harmonic-mean face permeability between two nodes (the conservative operator's faces).
double harmonic(double a, double b) { return a + b > 0 ? 2 * a * b / (a + b) : 0.0; }

TEST(SceneSeepage, SteadyProfileIsLinearAndSeepageForceReachesP0W) {
  const auto dir = run_scene("seepage", "seepage", "--no-images");
  const auto snaps = snapshots(dir);
  ASSERT_GE(snaps.size(), 3u);
  const Snapshot s = read_snapshot(snaps.back());
  const double P0 = s.P[0];  // the bottom row is held at P0
  ASSERT_GT(P0, 0);
  const double y0 = s.gy.front(), y1 = s.gy.back();
  double worst = 0;
  for (long j = 0; j < s.gny; ++j)
    for (long i = 0; i < s.gnx; ++i) {
      const double y = s.gy[j];
      const double lin = P0 * (y1 - y) / (y1 - y0);
      worst = std::max(worst, std::abs(s.P[j * s.gnx + i] - lin));
    }
  EXPECT_LT(worst, 0.01 * P0) << "largest deviation from the linear profile [Pa]";
  // Not trivially linear earlier: the first snapshot is still far from it.
  const Snapshot s0 = read_snapshot(snaps.front());
  double early = 0;
  for (long j = 0; j < s0.gny; ++j)
    early = std::max(early, std::abs(row_means(s0.P, s0.gnx, s0.gny)[j] -
                                     P0 * (y1 - s0.gy[j]) / (y1 - y0)));
  EXPECT_GT(early, 0.1 * P0);

  // Total vertical seepage force over all particles: -int dP/dy dA = P0 W at every step
  // (summed seepage = -int grad P dA, SPEC.md section 4; W = the grid's width).
  const Csv h = read_csv(dir / "history.csv");
  const std::vector<double> fy = h.col("seepage_fy");
  ASSERT_GE(fy.size(), 10u);
  const double W = s.gx.back() - s.gx.front();
  EXPECT_NEAR(fy.back(), P0 * W, 0.01 * P0 * W);
  // The force on the upper half of the rock grows to its plateau P0 W / 2 as the pressure
  // front arrives (the paper's Fig. 6).
  auto upper = [&](const Snapshot& q) {
    double f = 0;
    const double ymid = 0.5 * (q.gy.front() + q.gy.back());
    for (std::size_t k = 0; k < q.pos.size() / 3; ++k)
      if (q.pos[3 * k + 1] > ymid) f += q.force[3 * k + 1];
    return f;
  };
  const double plateau = 0.5 * P0 * W;
  const double f_first = upper(read_snapshot(snaps[1]));
  const double f_late = upper(read_snapshot(snaps[snaps.size() * 4 / 5]));
  const double f_end = upper(s);
  EXPECT_LT(f_first, 0.85 * plateau) << "the force grows, it does not start at the plateau";
  EXPECT_NEAR(f_end, plateau, 0.02 * plateau);
  EXPECT_NEAR(f_late, f_end, 0.002 * plateau) << "plateau";
}

TEST(SceneSeepage, SealDropMatchesSeriesResistanceAndFacesContrast) {
  const auto dir = run_scene("seepage-seal", "seepage_seal", "--no-images");
  const auto snaps = snapshots(dir);
  ASSERT_GE(snaps.size(), 4u);
  const Snapshot s = read_snapshot(snaps.back());
  const long nx = s.gnx, ny = s.gny;
  const double P0 = s.P[0], dy = s.gy[1] - s.gy[0];
  const double H = s.gy.back() - s.gy.front();
  // Series resistance of the rows of faces: each face row conducts the sum of its faces'
  // harmonic-mean permeabilities in parallel; the rows add in series.
  std::vector<double> r(static_cast<std::size_t>(ny - 1));
  double rtot = 0;
  for (long j = 0; j + 1 < ny; ++j) {
    double c = 0;
    for (long i = 0; i < nx; ++i) c += harmonic(s.K[j * nx + i], s.K[(j + 1) * nx + i]);
    r[j] = 1 / c;
    rtot += r[j];
  }
  // The seal's transition zone: the permeability of the rows from 0.2 H - dy to 0.3 H + dy.
  const auto kmean = row_means(s.K, nx, ny);
  const long jl = std::lround((0.2 * H) / dy) - 1, ju = std::lround((0.3 * H) / dy) + 1;
  ASSERT_LT(kmean[(jl + ju) / 2], 0.1 * kmean[jl - 3]) << "no seal on the grid";
  ASSERT_LT(kmean[(jl + ju) / 2], 0.1 * kmean[ju + 3]);
  double rseal = 0;
  for (long j = jl; j < ju; ++j) rseal += r[j];
  const double predicted = P0 * rseal / rtot;
  const auto pm = row_means(s.P, nx, ny);
  const double drop = pm[jl] - pm[ju];
  EXPECT_GT(drop, 0.6 * P0) << "the steep regime is across the seal";
  EXPECT_NEAR(drop, predicted, 0.03 * predicted);
  // Two linear regimes: the gradient in the seal is many times the matrix's.
  const double g_seal = drop / ((ju - jl) * dy);
  const double g_below = (pm[0] - pm[jl]) / (jl * dy), g_above = pm[ju] / ((ny - 1 - ju) * dy);
  EXPECT_GT(g_seal, 5 * g_below);
  EXPECT_GT(g_seal, 5 * g_above);

  // Contrasting seepage forces at the seal's two faces: the vertical force on the particles
  // of the lower and of the upper face (within one grid spacing inside the seal). The fluid
  // reaches the lower face first: it carries the larger force while the upper face is still
  // nearly unloaded.
  auto face_forces = [&](const Snapshot& q) {
    double lo = 0, up = 0;
    const std::size_t n = q.pos.size() / 3;
    for (std::size_t k = 0; k < n; ++k) {
      const double y = q.pos[3 * k + 1] - q.gy.front();
      if (y >= 0.2 * H && y < 0.2 * H + dy) lo += q.force[3 * k + 1];
      if (y > 0.3 * H - dy && y <= 0.3 * H) up += q.force[3 * k + 1];
    }
    return std::pair{lo, up};
  };
  const auto [lo_end, up_end] = face_forces(s);
  ASSERT_GT(lo_end, 0);
  ASSERT_GT(up_end, 0);
  // Across each face the force jumps: the seal side carries several times the matrix side.
  {
    double below = 0, above = 0;
    for (std::size_t k = 0; k < s.pos.size() / 3; ++k) {
      const double y = s.pos[3 * k + 1] - s.gy.front();
      if (y >= 0.2 * H - dy && y < 0.2 * H) below += s.force[3 * k + 1];
      if (y > 0.3 * H && y <= 0.3 * H + dy) above += s.force[3 * k + 1];
    }
    EXPECT_GT(lo_end, 2 * below) << "lower face: seal side vs matrix side";
    EXPECT_GT(up_end, 2 * above) << "upper face: seal side vs matrix side";
  }
  double best_contrast = 0;
  for (const auto& f : snaps) {
    const auto [lo, up] = face_forces(read_snapshot(f));
    if (lo > 0.3 * lo_end) best_contrast = std::max(best_contrast, lo / std::max(up, 1e-30));
  }
  EXPECT_GT(best_contrast, 3.0) << "lower face loaded long before the upper face";
}

}  // namespace
