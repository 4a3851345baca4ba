// gravity-extension (the paper's Fig. 9) over seeds 1-12 of the strength disorder: how
// robust the one vertical set is, beyond the built-in seed that the scene test checks. In
// tests/long (label long, not in the default run): 12 runs of ~20-40 s.
// Measured (17 December, columns lattice): seeds 1, 2, 7, 10 and 12 pass every check (3.4-4.5x,
// the set within 11 deg of vertical); in 3, 5, 6, 8, 9 and 11 the crack steps sideways from
// one column boundary to the next near the source and the set leans 20-44 deg; seed 4 is
// vertical but 2.7x. Five of twelve: the scene is not robust yet (issue 5 stays open); this
// test keeps that rate from falling.
#include <string>

#include "scenes/vertical_set.hpp"

namespace {

using namespace gscene;

TEST(GravityExtensionSeeds, FiveOfTwelveSeedsGrowOneVerticalSet) {
  const SeedStudy s = run_seed_study("gravity-extension", 12, [](const fs::path& dir) {
    return vertical_set_failures(measure_vertical_set(dir), 1000);
  });
  EXPECT_GE(s.pass, 5) << s.report;
  std::printf("%s", s.report.c_str());
}

}  // namespace
