// gravity-compression (the paper's Fig. 10) over seeds 1-12 of the strength disorder: how
// robust the two mirror-symmetric inclined sets are, beyond the built-in seed that the scene
// test checks. In tests/long (label long, not in the default run): 12 runs of ~15-25 s.
// Measured: seeds 1, 2, 3, 4, 6, 9, 10, 12 pass every check; 5 and 8 grow a horizontal sill
// from one leg late in the run, 7 and 11 a second, steeper leg on one side.
#include <regex>
#include <string>

#include "hydrofrac/core/scene/scene_io.hpp"
#include "scenes/conjugate_sets.hpp"

namespace {

using namespace gscene;

TEST(GravityCompressionSeeds, TwoThirdsOfTwelveSeedsGrowTheMirrorSymmetricSets) {
  const std::string text(hf::builtin_scene_text("gravity-compression"));
  const std::regex seed_line("\nseed = 1\n");
  ASSERT_TRUE(std::regex_search(text, seed_line));
  int pass = 0;
  std::string report;
  for (int seed = 1; seed <= 12; ++seed) {
    const fs::path file = run_root() / ("gravity_compression_seed" + std::to_string(seed) + ".toml");
    std::ofstream(file) << std::regex_replace(text, seed_line, "\nseed = " + std::to_string(seed) + "\n");
    const fs::path dir = run_scene(file.string(), "gravity_compression_seed" + std::to_string(seed),
                                   "--no-images");
    const std::string failures = conjugate_set_failures(measure_conjugate_sets(dir, 500));
    pass += failures.empty();
    report += "seed " + std::to_string(seed) + ": " + (failures.empty() ? "pass\n" : failures);
  }
  EXPECT_GE(pass, 8) << report;
  std::printf("%s%d of 12 seeds pass\n", report.c_str(), pass);
}

}  // namespace
