// gravity-extension (the paper's Fig. 9) over seeds 1-12 of the strength disorder: how
// robust the one vertical set is, beyond the built-in seed that the scene test checks. In
// tests/long (label long, not in the default run): 12 runs of ~20-60 s.
// Measured (20 December, columns lattice, single breaking, +-40 % disorder, the build without
// FMA contraction): seeds 2, 3, 5, 6, 7, 9, 10 and 12 pass every check (3.8-11.1x, the set
// within 12 deg of vertical); seed 4 is vertical but 2.99x, in seeds 1 and 8 the set leans
// 23-25 deg, in seed 11 it lies at 45 deg. With contraction (earlier on 20 December) seed 1
// passed too, 9 of 12: the avalanches are chaotic, so a change of the last bits moves single
// seeds either way. With batch breaking and +-60 % (until 18 December) 5 of 12 passed. This
// test keeps the rate from falling below two thirds.
#include <string>

#include "scenes/vertical_set.hpp"

namespace {

using namespace gscene;

TEST(GravityExtensionSeeds, TwoThirdsOfTwelveSeedsGrowOneVerticalSet) {
  const SeedStudy s = run_seed_study("gravity-extension", 12, [](const fs::path& dir) {
    return vertical_set_failures(measure_vertical_set(dir), 1000);
  });
  EXPECT_GE(s.pass, 8) << s.report;
  std::printf("%s", s.report.c_str());
}

}  // namespace
