// The gravity scenes (the paper's Fig. 9-10, SPEC.md section 6), run through the real
// program and measured from `hydrofrac analyze` and events.csv: under lateral extension one
// vertical crack set rises from the bottom source; under lateral compression two inclined,
// mirror-symmetric sets do.
#include <cmath>
#include <numbers>

#include "conjugate_sets.hpp"
#include "gscene_run.hpp"
#include "vertical_set.hpp"

namespace {

using namespace gscene;

// Measured (seed 2, the built-in seed, columns lattice, single breaking, 1000 steps): 155
// broken springs, cracks at 86.6 deg, the set at 85.1 deg, 710 m x 156 m (4.6x) from the
// source up. Eight of seeds 1-12 pass (tests/long/test_gravity_extension_seeds.cpp; seed 1,
// the built-in seed until FMA contraction was turned off, no longer does): like
// gravity-compression's below, this test holds for this build's bits, not for any seed.
TEST(SceneGravity, ExtensionGrowsOneVerticalFractureFromTheBottomSource) {
  const auto dir = run_scene("gravity-extension", "gravity_extension", "--no-images");
  const VerticalSet v = measure_vertical_set(dir);
  EXPECT_EQ(vertical_set_failures(v, 1000), "")
      << v.broken << " broken, cracks at " << v.crack_deg << " deg, the set at " << v.shape_deg
      << " deg, " << v.height << " m x " << v.width << " m from y = " << v.ymin;
}

// Measured (seed 1, 350 steps): left 86 breaks along 118.2 deg (anisotropy 0.77), right 83
// along 57.4 deg (0.89), mirror images within 4.3 deg, 340 m x 264 m. Seeds 1-12: 8 pass
// (tests/long/test_gravity_compression_seeds.cpp). The avalanches are chaotic: a source
// rate changed by 1e-8 to 3e-6 (relative) gives the same V in 6 of 8 runs and a sill on the
// right in 2, like a change of seed. The test therefore holds for this build's bits (the
// same on any thread count, and on any machine with the same compiler and CPU flags).
TEST(SceneGravity, CompressionGrowsTwoInclinedMirrorSymmetricSets) {
  const auto dir = run_scene("gravity-compression", "gravity_compression", "--no-images");
  const ConjugateSets c = measure_conjugate_sets(dir, 500);  // the source's x [m]
  EXPECT_EQ(conjugate_set_failures(c), "")
      << "left " << c.left.n << " along " << c.left.direction_deg << " (" << c.left.anisotropy
      << "), right " << c.right.n << " along " << c.right.direction_deg << " ("
      << c.right.anisotropy << ")";
}

}  // namespace
