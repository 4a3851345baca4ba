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
#include <string>
#include <vector>

#include "hydrofrac/core/io/h5_file.hpp"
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
