// gravity-extension (the paper's Fig. 9) over seeds 1-12 of the strength disorder: how
// robust the one vertical set is, beyond the built-in seed that the scene test checks. In
// tests/long (label long, not in the default run): 12 runs of ~20-60 s.
// Measured (20 December, columns lattice, single breaking, +-40 % disorder): seeds 1, 2, 3,
// 5, 6, 7, 9, 10 and 12 pass every check (3.9-11.1x, the set within 14 deg of vertical);
// seed 4 is vertical but 2.99x, in seed 8 the set leans 25 deg, in seed 11 the crack turns
// onto a 30-degree lattice line at 250 m. With batch breaking and +-60 % (until 18 December)
// 5 of 12 passed. This test keeps the rate from falling.
#include <string>

#include "scenes/vertical_set.hpp"

namespace {

using namespace gscene;

TEST(GravityExtensionSeeds, NineOfTwelveSeedsGrowOneVerticalSet) {
  const SeedStudy s = run_seed_study("gravity-extension", 12, [](const fs::path& dir) {
    return vertical_set_failures(measure_vertical_set(dir), 1000);
  });
  EXPECT_GE(s.pass, 9) << s.report;
  std::printf("%s", s.report.c_str());
}

}  // namespace
