// gravity-compression (the paper's Fig. 10) over seeds 1-12 of the strength disorder: how
// robust the two mirror-symmetric inclined sets are, beyond the built-in seed that the scene
// test checks. In tests/long (label long, not in the default run): 12 runs of ~15-25 s.
// Measured: seeds 1, 2, 3, 4, 6, 9, 10, 12 pass every check; 5 and 8 grow a horizontal sill
// from one leg late in the run, 7 and 11 a second, steeper leg on one side.
#include <string>

#include "scenes/conjugate_sets.hpp"

namespace {

using namespace gscene;

TEST(GravityCompressionSeeds, TwoThirdsOfTwelveSeedsGrowTheMirrorSymmetricSets) {
  const SeedStudy s = run_seed_study("gravity-compression", 12, [](const fs::path& dir) {
    return conjugate_set_failures(measure_conjugate_sets(dir, 500));
  });
  EXPECT_GE(s.pass, 8) << s.report;
  std::printf("%s", s.report.c_str());
}

}  // namespace
