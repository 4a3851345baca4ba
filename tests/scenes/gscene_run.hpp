// Helpers for the scene tests: run the real `hydrofrac` program (HYDROFRAC_APP) into a fresh
// directory under the build tree, and read what it wrote: `hydrofrac analyze` JSON,
// history.csv / events.csv, and the HDF5 snapshots through the io layer.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

#include "hydrofrac/core/io/h5_file.hpp"
#include "hydrofrac/core/scene/scene_io.hpp"
#include "scene_run.hpp"

namespace gscene {

namespace fs = std::filesystem;

// The program runner and the JSON readers are shared with the point-source scene tests.
using scene_test::analyze;
using scene_test::Csv;
using scene_test::json_array;
using scene_test::json_number;
using scene_test::read_csv;
using scene_test::run_root;

// Runs `hydrofrac run SCENE --out DIR --force --quiet ARGS`; returns the run directory.
inline fs::path run_scene(const std::string& scene, const std::string& tag,
                          const std::string& args = "") {
  const fs::path dir = run_root() / tag;
  std::error_code ec;
  fs::remove_all(dir, ec);
  const std::string cmd = std::string("\"") + HYDROFRAC_APP + "\" run " + scene + " --out \"" +
                          dir.string() + "\" --force --quiet " + args + " > \"" +
                          (run_root() / (tag + ".log")).string() + "\" 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(rc, 0) << cmd << "\nsee " << (run_root() / (tag + ".log"));
  return dir;
}

// Runs built-in scene `name` with its strength-disorder seed (the text's one `seed = N` line,
// comment included) set to `seed`, from a copy of its text under the run root; returns the
// run directory.
inline fs::path run_builtin_seed(const std::string& name, int seed, const std::string& args = "") {
  const std::string text(hf::builtin_scene_text(name));
  const std::regex seed_line("\nseed = [0-9]+[^\n]*\n");
  const auto lines = std::distance(std::sregex_iterator(text.begin(), text.end(), seed_line),
                                   std::sregex_iterator());
  EXPECT_EQ(lines, 1) << name << " needs exactly one 'seed = N' line";
  std::string tag = name + "_seed" + std::to_string(seed);
  std::replace(tag.begin(), tag.end(), '-', '_');
  const fs::path file = run_root() / (tag + ".toml");
  const std::string seeded = "\nseed = " + std::to_string(seed) + "\n";
  std::ofstream(file) << std::regex_replace(text, seed_line, seeded);
  return run_scene(file.string(), tag, args);
}

// A seed study: built-in scene `name` run over seeds 1..n (run_builtin_seed, no pictures);
// check(dir) returns what fails, "" when the run passes. The report has a line per seed.
struct SeedStudy {
  int pass = 0;
  std::string report;
};
template <class Check>
SeedStudy run_seed_study(const std::string& name, int n, Check check) {
  SeedStudy s;
  for (int seed = 1; seed <= n; ++seed) {
    const std::string failures = check(run_builtin_seed(name, seed, "--no-images"));
    s.pass += failures.empty();
    s.report += "seed " + std::to_string(seed) + ": " + (failures.empty() ? "pass\n" : failures);
  }
  s.report += std::to_string(s.pass) + " of " + std::to_string(n) + " seeds pass\n";
  return s;
}

// Snapshot files of a run, in step order.
inline std::vector<fs::path> snapshots(const fs::path& dir) {
  std::vector<fs::path> v;
  for (const auto& e : fs::directory_iterator(dir / "snapshots"))
    if (e.path().extension() == ".h5") v.push_back(e.path());
  std::sort(v.begin(), v.end());
  return v;
}

struct Snapshot {
  long step = 0;
  long gnx = 0, gny = 0;
  std::vector<double> gx, gy, P, K;  // grid: node coordinates and fields (row j*nx+i)
  std::vector<double> pos, force;    // particles: xyz triples, external (seepage) force
};

inline Snapshot read_snapshot(const fs::path& file) {
  Snapshot s;
  auto f = hf::io::H5File::open_read(file);
  auto g = f.open_group("grid");
  s.gnx = g.attribute_int("nx");
  s.gny = g.attribute_int("ny");
  s.gx = g.read<double>("x");
  s.gy = g.read<double>("y");
  s.P = g.read<double>("P");
  s.K = g.read<double>("permeability");
  auto p = f.open_group("particles");
  s.pos = p.read<double>("position");
  s.force = p.read<double>("external_force");
  s.step = f.attribute_int("step");
  return s;
}

}  // namespace gscene
