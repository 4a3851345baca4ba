// Elastic constants of the central-force triangular lattice (SPEC.md sections 2 and 8):
// E2D = 2k/sqrt(3), nu2D = 1/3, isotropic (loading at 0, 30 and 90 degrees to the rows),
// and the lithostatic state under gravity with fixed side walls and bottom:
// sigma_v = rho_eff g depth, sigma_h / sigma_v = nu2D = 1/3. The uniaxial test and the
// gravity column are core's (elastic_constants.hpp, lithostatic_stress.hpp), shared with
// `hydrofrac study`.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <ostream>
#include <vector>

#include "hydrofrac/core/elastic_constants.hpp"
#include "hydrofrac/core/lattice_builder.hpp"
#include "hydrofrac/core/lithostatic_stress.hpp"
#include "hydrofrac/core/mechanics.hpp"

namespace {

using namespace hf;
constexpr real kSqrt3 = 1.7320508075688772;

struct Case {
  real theta;    // lattice rotation [deg]
  bool along_y;  // walls normal to y
  const char* name;
  LatticeOrientation orientation = LatticeOrientation::rows;  // the lattice before rotation
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }  // stable ctest names

class UniaxialStress : public ::testing::TestWithParam<Case> {};

// Frictionless walls on straight lattice lines (every edge disc touches), free other sides:
// a true uniaxial-stress boundary value problem; the lateral strain is not prescribed.
TEST_P(UniaxialStress, GivesE2DAndNu2DInTheInterior) {
  UniaxialTest t;
  t.theta_deg = GetParam().theta;
  t.along_y = GetParam().along_y;
  t.orientation = GetParam().orientation;
  const UniaxialResult u = uniaxial_squeeze(t);
  EXPECT_TRUE(u.relax.converged) << "residual " << u.relax.residual;
  EXPECT_GT(u.interior, 200u);
  const real E_exact = lattice_young_modulus(t.k);
  std::printf("%s: E2D / (2k/sqrt3) = %.5f, nu2D = %.5f\n", GetParam().name, u.E / E_exact, u.nu);
  EXPECT_LT(u.s_load, 0) << "compression is negative (positive = extensional)";
  EXPECT_NEAR(u.E / E_exact, 1.0, 0.01) << "E2D measured " << u.E;
  EXPECT_NEAR(u.nu / lattice_poisson_ratio, 1.0, 0.01) << "nu2D measured " << u.nu;
  EXPECT_LT(std::fabs(u.s_side), 0.01 * std::fabs(u.s_load));
  EXPECT_LT(std::fabs(u.s_shear), 0.01 * std::fabs(u.s_load));
}

// Load axis relative to the lattice rows: 90 deg (rows horizontal, walls top/bottom),
// 30 deg and 90 deg after rotating the lattice (walls left/right on its straight columns);
// and the columns lattice as built (orientation = "columns", bonds at 90 and +-30 deg),
// squeezed between side walls on its straight columns (load across them), and turned by
// 30 deg (bonds at 0, 60, 120 deg) between top and bottom walls on its straight lines.
INSTANTIATE_TEST_SUITE_P(
    Orientations, UniaxialStress,
    ::testing::Values(Case{0, true, "rows0_load90"}, Case{30, false, "rows30_load0"},
                      Case{90, false, "rows90_load0"},
                      Case{0, false, "columns0_load0", LatticeOrientation::columns},
                      Case{30, true, "columns30_load90", LatticeOrientation::columns}),
    [](const auto& info) { return std::string(info.param.name); });

// Isotropy at any angle, also along a bond (0 deg) and at 17 deg: the outer ring of a
// block gets the affine displacement of a uniaxial STRAIN eps along n = (cos phi, sin phi);
// the interior relaxes from the reference state; the interior stress in the (n, t) frame
// gives nu = sigma_tt / sigma_nn (= lambda / (lambda + 2 mu) in 2D) and
// E = sigma_nn (1 - nu^2) / eps, and sigma_nt = 0.
class RotatedStrain : public ::testing::TestWithParam<real> {};

TEST_P(RotatedStrain, StiffnessIsIsotropic) {
  const real phi = GetParam() * M_PI / 180, k = 1.5, eps = 1e-4;
  LatticeSpec s;
  s.nx = 40;
  s.ny = 46;
  s.stiffness = k;
  Lattice L = build_lattice(s);
  auto& p = L.particles;
  const std::vector<real> X = p.x, Y = p.y;
  const real cx = 0.5 * (s.nx - 0.5), cy = 0.5 * (s.ny - 1) * 0.5 * kSqrt3;
  const real nx = std::cos(phi), ny = std::sin(phi);
  for (index_t q = 0; q < p.size(); ++q) {
    if (!(p.flags[q] & particle_boundary)) continue;
    p.flags[q] |= particle_fixed;
    const real proj = nx * (X[q] - cx) + ny * (Y[q] - cy);  // u = eps n (n . X)
    p.x[q] += eps * nx * proj;
    p.y[q] += eps * ny * proj;
  }
  MechanicsParams mp;
  mp.tolerance = 1e-13;
  Mechanics m(p, L.bonds, mp);
  ASSERT_TRUE(m.relax().converged);
  StressField st;
  m.compute_stress(st);
  real snn = 0, stt = 0, snt = 0;
  int count = 0;
  for (index_t j = 8; j < s.ny - 8; ++j)
    for (index_t i = 8; i < s.nx - 8; ++i) {
      const index_t q = j * s.nx + i;
      const real a = st.sxx[q], b = st.syy[q], c = st.sxy[q];
      snn += nx * nx * a + ny * ny * b + 2 * nx * ny * c;
      stt += ny * ny * a + nx * nx * b - 2 * nx * ny * c;
      snt += nx * ny * (b - a) + (nx * nx - ny * ny) * c;
      ++count;
    }
  snn /= count, stt /= count, snt /= count;
  const real nu = stt / snn;
  const real E = snn * (1 - nu * nu) / eps;
  std::printf("phi %.0f deg: E2D / (2k/sqrt3) = %.5f, nu2D = %.5f\n", GetParam(), E / lattice_young_modulus(k), nu);
  EXPECT_NEAR(E / lattice_young_modulus(k), 1.0, 0.01) << E;
  EXPECT_NEAR(nu / lattice_poisson_ratio, 1.0, 0.01) << nu;
  EXPECT_LT(std::fabs(snt), 0.01 * std::fabs(snn));
}

INSTANTIATE_TEST_SUITE_P(LoadingAngles, RotatedStrain, ::testing::Values(0.0, 17.0, 30.0, 90.0),
                         [](const auto& info) {
                           return "deg" + std::to_string(static_cast<int>(info.param));
                         });

// Gravity with fixed (stiff elastic) side walls and bottom, free top: the lithostatic state.
TEST(Gravity, LithostaticStressAndLateralRatioOneThird) {
  const GravityColumnResult r = settle_gravity_column({});
  ASSERT_TRUE(r.relax.converged) << r.relax.residual;
  const LithostaticMeasure& m = r.measure;
  ASSERT_GT(m.n, 1000u);
  std::printf("gravity: worst |sigma_v/(rho g depth) - 1| = %.4f, worst |3 sigma_h/sigma_v - 1| = %.4f, mean ratio %.5f\n",
              m.worst_sigma_v, m.worst_ratio, m.mean_ratio);
  EXPECT_LT(m.worst_sigma_v, 0.02) << "sigma_v = rho_eff g depth within 2 %";
  EXPECT_LT(m.worst_ratio, 0.03) << "sigma_h / sigma_v = 1/3 within 3 %, mean " << m.mean_ratio;
}

}  // namespace
