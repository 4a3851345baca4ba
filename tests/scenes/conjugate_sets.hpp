// The gravity-compression check (the paper's Fig. 10): the breaks left and right of the
// bottom source form two inclined, elongated, mirror-symmetric sets, and the whole pattern
// is not one narrow vertical band. Shared by the scene test (the built-in seed) and the
// seed study in tests/long.
#pragma once
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "gscene_run.hpp"
#include "hydrofrac/core/fracture_stats.hpp"

namespace gscene {

struct ConjugateSets {
  std::size_t n = 0;
  hf::PointSetAxis left, right;  // break positions x < source, x > source
  double width = 0, height = 0;  // extent of all breaks [m]
};

// Reads events.csv and `hydrofrac analyze` of run directory `dir`; `xs` is the source's x.
inline ConjugateSets measure_conjugate_sets(const fs::path& dir, double xs) {
  const Csv ev = read_csv(dir / "events.csv");
  const std::vector<double> x = ev.col("x"), y = ev.col("y");
  std::vector<double> lx, ly, rx, ry;
  for (std::size_t k = 0; k < x.size() && k < y.size(); ++k) {
    if (x[k] < xs) lx.push_back(x[k]), ly.push_back(y[k]);
    if (x[k] > xs) rx.push_back(x[k]), ry.push_back(y[k]);
  }
  ConjugateSets c;
  c.n = x.size();
  c.left = hf::point_set_axis(lx, ly);
  c.right = hf::point_set_axis(rx, ry);
  const std::string j = analyze(dir);
  c.width = json_number(j, "width");
  c.height = json_number(j, "height");
  return c;
}

// The checks that fail, one per line; empty when the run shows the two sets.
inline std::string conjugate_set_failures(const ConjugateSets& c) {
  std::ostringstream f;
  const double n = static_cast<double>(c.n);
  const double l = c.left.direction_deg - 90, r = c.right.direction_deg - 90;
  if (c.n <= 20) f << "only " << c.n << " breaks\n";
  if (c.left.n <= 0.25 * n) f << "no set left of the source (" << c.left.n << " of " << c.n << ")\n";
  if (c.right.n <= 0.25 * n) f << "no set right of the source (" << c.right.n << " of " << c.n << ")\n";
  // Each set is elongated and inclined 20-70 deg from the vertical.
  if (c.left.anisotropy <= 0.5) f << "left set not elongated: anisotropy " << c.left.anisotropy << "\n";
  if (c.right.anisotropy <= 0.5) f << "right set not elongated: anisotropy " << c.right.anisotropy << "\n";
  if (!(std::abs(l) > 20 && std::abs(l) < 70)) f << "left set direction " << c.left.direction_deg << "\n";
  if (!(std::abs(r) > 20 && std::abs(r) < 70)) f << "right set direction " << c.right.direction_deg << "\n";
  // Mirror images: one leans left, the other right, by about the same angle.
  if (!(l * r < 0)) f << "both sets lean the same way\n";
  if (!(std::abs(c.left.direction_deg - (180 - c.right.direction_deg)) < 15))
    f << "not mirror images: " << c.left.direction_deg << " vs 180 - " << c.right.direction_deg << "\n";
  // Not a single vertical fracture: the pattern is not a narrow vertical band.
  if (!(c.height < 3 * c.width)) f << "a narrow vertical band: " << c.height << " m x " << c.width << " m\n";
  return f.str();
}

}  // namespace gscene
