// Scene enum spellings, output field names, diagnostics and the "did you mean" matcher.
#include <algorithm>
#include <cctype>

#include "hydrofrac/core/scene/scene_io.hpp"
#include "scene_enums.hpp"

namespace hf {

using scene_detail::enum_name;

std::string_view to_string(LatticeOrientation e) { return enum_name(e); }
std::string_view to_string(DisorderKind e) { return enum_name(e); }
std::string_view to_string(RelaxationScheme e) { return enum_name(e); }
std::string_view to_string(BreakingMode e) { return enum_name(e); }
std::string_view to_string(PressureOperator e) { return enum_name(e); }
std::string_view to_string(PressureIntegrator e) { return enum_name(e); }
std::string_view to_string(CoefficientUpdate e) { return enum_name(e); }
std::string_view to_string(BoundaryType e) { return enum_name(e); }
std::string_view to_string(SourceKind e) { return enum_name(e); }
std::string_view to_string(LoadingMode e) { return enum_name(e); }

const std::vector<std::string>& output_field_names() {
  static const std::vector<std::string> names{
      "displacement", "velocity",     "stress",         "force",          "seepage_force",
      "radius",       "fluid_radius", "strength",       "pressure",       "porosity",
      "permeability", "solid_fraction", "solid_velocity", "number_density"};
  return names;
}

std::string SceneDiagnostic::text() const {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line) + ":" + std::to_string(column);
  s += ": ";
  if (!key.empty()) s += "key '" + key + "': ";
  s += message;
  return s;
}

namespace {
std::string join_diagnostics(const std::vector<SceneDiagnostic>& d) {
  std::string s;
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (i) s += '\n';
    s += d[i].text();
  }
  if (d.empty()) s = "invalid scene";
  return s;
}

std::string normalise(std::string_view w) {
  std::string s(w);
  for (char& c : s) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (c == '-') c = '_';
  }
  return s;
}

// Optimal-string-alignment distance (Levenshtein plus adjacent transpositions).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}
}  // namespace

SceneError::SceneError(std::vector<SceneDiagnostic> diagnostics)
    : std::runtime_error(join_diagnostics(diagnostics)), diagnostics_(std::move(diagnostics)) {}

std::string nearest_name(std::string_view word, const std::vector<std::string>& candidates) {
  if (word.size() > 200) return {};
  const std::string w = normalise(word);
  std::string best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(w, normalise(c));
    if (d < best_d) best_d = d, best = c;
  }
  const std::size_t limit = w.size() <= 3 ? 1 : std::max<std::size_t>(2, w.size() / 3);
  if (!best.empty() && best_d <= limit) return best;
  // A fragment of a longer name ("modulus" -> "young_modulus").
  if (w.size() >= 4) {
    std::string frag;
    for (const auto& c : candidates) {
      const std::string nc = normalise(c);
      if (nc.find(w) != std::string::npos && (frag.empty() || c.size() < frag.size())) frag = c;
    }
    if (!frag.empty()) return frag;
  }
  return {};
}

}  // namespace hf
