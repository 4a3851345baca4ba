// The gravity-extension check (the paper's Fig. 9): one crack set rises from the bottom
// source, its cracks and the set itself vertical within 15 degrees, at least 3 times taller
// than wide. Read from `hydrofrac analyze` of a real run. Shared by the scene test (the
// built-in seed) and the seed study in tests/long.
#pragma once
#include <cmath>
#include <sstream>
#include <string>

#include "gscene_run.hpp"

namespace gscene {

struct VerticalSet {
  double broken = 0, largest_cluster = 0;
  double width = 0, height = 0, ymin = 0;  // extent of all breaks [m]
  double shape_deg = 0;                    // the set's principal direction
  double crack_deg = 0;                    // the cracks' principal direction
};

inline VerticalSet measure_vertical_set(const fs::path& dir) {
  const std::string j = analyze(dir);
  VerticalSet v;
  v.broken = json_number(j, "broken_springs");
  v.largest_cluster = json_number(j, "largest_cluster");
  v.width = json_number(j, "width");
  v.height = json_number(j, "height");
  v.ymin = json_number(j, "ymin");
  v.shape_deg = json_number(j, "shape_direction_deg");
  v.crack_deg = json_number(j, "principal_direction_deg");
  return v;
}

// What fails, one line each ("" when all holds); H is the box height [m].
inline std::string vertical_set_failures(const VerticalSet& v, double H) {
  std::ostringstream f;
  if (!(v.broken > 20)) f << "only " << v.broken << " broken springs\n";
  if (!(v.ymin < 0.1 * H)) f << "the set starts at y = " << v.ymin << " m, not at the source\n";
  if (!(v.height > 0.3 * H)) f << "it rises only " << v.height << " m\n";
  if (!(v.height >= 3 * v.width))
    f << "height " << v.height << " m < 3 x width " << v.width << " m\n";
  if (!(std::abs(v.shape_deg - 90) <= 15)) f << "the set lies at " << v.shape_deg << " deg\n";
  if (!(std::abs(v.crack_deg - 90) <= 15)) f << "the cracks lie at " << v.crack_deg << " deg\n";
  if (!(v.largest_cluster <= v.broken)) f << "largest cluster > broken springs\n";
  return f.str();
}

}  // namespace gscene
