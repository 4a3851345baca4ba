// Scene files -> Scene: TOML syntax, sections, per-key checks (scene_schema.cpp), then the
// cross-field checks below; every problem is collected into one SceneError.
#include <algorithm>
#include <fstream>
#include <sstream>

#include "hydrofrac/core/lattice_builder.hpp"
#include "scene_schema.hpp"

namespace hf {

using namespace scene_detail;

namespace scene_detail {

namespace {
std::string m_str(real v) { return format_real(v) + " m"; }

bool strain_mode(LoadingMode m) {
  return m == LoadingMode::extension || m == LoadingMode::compression ||
         m == LoadingMode::pure_shear || m == LoadingMode::uniaxial;
}
}  // namespace

void check_sweep_fields(const Scene& s, Ctx& c);

void check_scene(const Scene& s, Ctx& c) {
  const auto& L = s.lattice;
  const real W = L.width, H = L.height, a = lattice_spacing(L);
  // Lattice: at least two rows (or columns, and particles per column), and a size a run
  // can hold in memory.
  const bool columns = L.orientation == LatticeOrientation::columns;
  const real along_y = columns ? H / a : H / (a * 0.86602540378443864676);
  const real along_x = columns ? W / (a * 0.86602540378443864676) : static_cast<real>(L.nx);
  const bool lattice_ok = !c.refused({"lattice."});
  if (lattice_ok && !(along_y >= 1.5))
    c.error_at("lattice.height", "lattice.height",
               std::string("the box holds fewer than 2 ") +
                   (columns ? "particles per column" : "rows of particles") +
                   " at spacing a = width / nx = " + m_str(a) + "; raise height or nx");
  else if (lattice_ok && along_y * along_x > 5e7)
    c.error_at("lattice.nx", "lattice.nx",
               "the lattice would have " + format_real(std::round(along_y) * std::round(along_x)) +
                   " particles (more than 5e7); lower nx or the aspect ratio height / width");

  // Fluid grid: at least 2 x 2 nodes.
  if (s.fluid.enabled && lattice_ok && !c.refused({"fluid."})) {
    const real cells_x = std::round(W / (s.fluid.grid_ratio * a));
    const real dx = cells_x >= 1 ? W / cells_x : 0;
    const real cells_y = dx > 0 ? std::round(H / dx) : 0;
    if (!(cells_x >= 1 && cells_y >= 1))
      c.error_at("fluid.grid_ratio", "fluid.grid_ratio",
                 "the pressure grid would have fewer than 2 x 2 nodes; lower grid_ratio");
    else if ((cells_x + 1) * (cells_y + 1) > 1e8)
      c.error_at("fluid.grid_ratio", "fluid.grid_ratio", "the pressure grid would exceed 1e8 nodes");
    const std::pair<const char*, const BoundarySide*> sides[] = {
        {"bottom", &s.fluid.bottom}, {"top", &s.fluid.top}, {"left", &s.fluid.left},
        {"right", &s.fluid.right}};
    for (const auto& [name, b] : sides) {
      if (b->type != BoundaryType::no_flow) continue;
      const std::string k = std::string("fluid.") + name;
      if (b->value != 0)
        c.error_at(k + ".value", k + ".value", "only used with type = 'dirichlet' (type is 'no-flow')");
      if (b->ramp_rate != 0)
        c.error_at(k + ".ramp_rate", k + ".ramp_rate",
                   "only used with type = 'dirichlet' (type is 'no-flow')");
    }
  }

  for (std::size_t i = 0; i < s.sources.size(); ++i) {
    const auto& src = s.sources[i];
    const std::string k = "source[" + std::to_string(i) + "]";
    if (!lattice_ok || c.refused({k + "."})) continue;
    if (!(src.x >= 0 && src.x <= W))
      c.error_at(k + ".x", k + ".x",
                 "source at x = " + m_str(src.x) + " is outside the box [0, " + m_str(W) + "]");
    if (!(src.y >= 0 && src.y <= H))
      c.error_at(k + ".y", k + ".y",
                 "source at y = " + m_str(src.y) + " is outside the box [0, " + m_str(H) + "]");
    if (src.radius > std::max(W, H))
      c.error_at(k + ".radius", k + ".radius", "disc radius larger than the box");
    if (src.kind == SourceKind::pressure_rate && src.rate < 0)
      c.error_at(k + ".rate", k + ".rate", "a pressure-rate source needs rate >= 0");
  }

  for (std::size_t i = 0; i < s.layers.size(); ++i) {
    const auto& l = s.layers[i];
    const std::string k = "layer[" + std::to_string(i) + "]";
    if (!lattice_ok || c.refused({k + "."})) continue;
    if (!(l.y_min >= 0 && l.y_min < H))
      c.error_at(k + ".y_min", k + ".y_min",
                 "y_min = " + m_str(l.y_min) + " is outside the box [0, " + m_str(H) + ")");
    if (!(l.y_max > 0 && l.y_max <= H))
      c.error_at(k + ".y_max", k + ".y_max",
                 "y_max = " + m_str(l.y_max) + " is outside the box (0, " + m_str(H) + "]");
    if (!(l.y_min < l.y_max))
      c.error_at(k + ".y_max", k + ".y_max", "y_max must be greater than y_min");
  }

  if (c.refused({"loading."})) return check_sweep_fields(s, c);
  const auto& ld = s.loading;
  const std::string mode(to_string(ld.mode));
  if (strain_mode(ld.mode) && !(ld.strain_rate > 0))
    c.error_at("loading.strain_rate", "loading.strain_rate",
               "mode = '" + mode + "' needs strain_rate > 0");
  if (!strain_mode(ld.mode) && ld.strain_rate != 0)
    c.error_at("loading.strain_rate", "loading.strain_rate",
               "only used with mode = 'extension', 'compression', 'pure-shear' or 'uniaxial' "
               "(mode is '" + mode + "')");
  if (ld.mode == LoadingMode::servo && !(ld.stress_x > 0 || ld.stress_y > 0))
    c.error_at("loading.mode", "loading.mode", "mode = 'servo' needs stress_x > 0 or stress_y > 0");
  if (ld.mode != LoadingMode::servo)
    for (const auto& [name, v] : {std::pair{"stress_x", ld.stress_x}, std::pair{"stress_y", ld.stress_y}})
      if (v != 0)
        c.error_at(std::string("loading.") + name, std::string("loading.") + name,
                   "only used with mode = 'servo' (mode is '" + mode + "')");
  if (ld.mode != LoadingMode::velocity)
    for (const auto& [name, v] :
         {std::pair{"velocity_left", ld.velocity_left}, std::pair{"velocity_right", ld.velocity_right},
          std::pair{"velocity_bottom", ld.velocity_bottom}, std::pair{"velocity_top", ld.velocity_top}})
      if (v != 0)
        c.error_at(std::string("loading.") + name, std::string("loading.") + name,
                   "only used with mode = 'velocity' (mode is '" + mode + "')");

  check_sweep_fields(s, c);
}

void check_sweep_fields(const Scene& s, Ctx& c) {
  if (c.refused({"sweep."})) return;
  const auto& sw = s.sweep;
  if (sw.key.empty()) {
    if (!sw.values.empty()) c.error_at("sweep.key", "sweep.key", "a sweep needs a key");
  } else {
    if (sw.values.empty()) c.error_at("sweep.values", "sweep.values", "a sweep needs values");
    if (!sw.labels.empty() && sw.labels.size() != sw.values.size())
      c.error_at("sweep.labels", "sweep.labels",
                 "needs one label per value (" + std::to_string(sw.values.size()) + "), got " +
                     std::to_string(sw.labels.size()));
  }
}

namespace {

toml::table parse_toml(std::string_view text, Ctx& c) {
  try {
    return toml::parse(text, c.file);
  } catch (const toml::parse_error& e) {
    c.error(e.source(), "", "TOML syntax error: " + std::string(e.description()));
    return {};
  }
}

template <class S>
void read_array(const toml::node& v, std::vector<S>& out, const TableSchema<S>& schema, Ctx& c,
                const std::string& name) {
  const auto* arr = v.as_array();
  if (!arr || !arr->is_array_of_tables()) {
    c.error(v.source(), name, "expected an array of tables: write each one as [[" + name + "]]");
    return;
  }
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto& t = *arr->get(i)->as_table();
    const std::string k = name + "[" + std::to_string(i) + "]";
    c.where[k] = t.source();
    S item;
    read_table(t, item, schema, c, k);
    out.push_back(item);
  }
}

// The sweep key must be settable, and every value must pass the key's checks and give a
// valid scene.
void check_sweep(const Scene& s, const toml::table& root, Ctx& c) {
  const auto& sw = s.sweep;
  if (sw.key.empty() || sw.values.empty()) return;
  const toml::array* values = root["sweep"]["values"].as_array();
  const std::string k = sw.key;
  const bool forbidden = k.rfind("scene.", 0) == 0 || k.rfind("sweep.", 0) == 0;
  Scene probe = s;
  Ctx dry{c.file, "", {}, {}};
  if (forbidden || !values || !apply_setting(probe, k, *values->get(0), dry)) {
    std::string msg = "'" + k + "' is not a key that a sweep can vary";
    const std::string near = nearest_name(k, all_dotted_keys());
    if (!near.empty() && near != k) msg += "; did you mean '" + near + "'?";
    c.error_at("sweep.key", "sweep.key", msg);
    return;
  }
  for (std::size_t i = 0; i < values->size(); ++i) {
    Scene v = s;
    v.sweep = {};
    Ctx vc{c.file, "sweep value " + std::to_string(i) + ": ", {}, c.where};
    apply_setting(v, k, *values->get(i), vc);
    if (vc.diags.empty()) check_scene(v, vc);
    for (auto& d : vc.diags) {
      if (d.line == 0) {  // point at the value that caused it
        const auto& r = values->get(i)->source();
        d.line = static_cast<int>(r.begin.line);
        d.column = static_cast<int>(r.begin.column);
      }
      c.diags.push_back(std::move(d));
    }
  }
}

[[noreturn]] void throw_sorted(std::vector<SceneDiagnostic> d) {
  std::stable_sort(d.begin(), d.end(), [](const SceneDiagnostic& a, const SceneDiagnostic& b) {
    const int la = a.line > 0 ? a.line : 1 << 30, lb = b.line > 0 ? b.line : 1 << 30;
    return la != lb ? la < lb : a.column < b.column;
  });
  throw SceneError(std::move(d));
}

}  // namespace
}  // namespace scene_detail

Scene parse_scene_string(std::string_view text, std::string_view display_name) {
  Ctx c{std::string(display_name), "", {}, {}};
  const toml::table root = parse_toml(text, c);
  if (!c.diags.empty()) throw_sorted(std::move(c.diags));

  Scene s;
  for (auto&& [key, v] : root) {
    const std::string name(key.str());
    c.where[name] = v.source();
    if (name == "source") {
      read_array(v, s.sources, source_schema(), c, name);
      continue;
    }
    if (name == "layer") {
      read_array(v, s.layers, layer_schema(), c, name);
      continue;
    }
    const auto* t = v.as_table();
    auto table = [&](const auto& schema, auto& section) {
      if (!t) return c.error(v.source(), name, "expected a section [" + name + "], got " + describe_type(v));
      read_table(*t, section, schema, c, name);
    };
    if (name == "scene") table(scene_info_schema(), s.scene);
    else if (name == "lattice") table(lattice_schema(), s.lattice);
    else if (name == "relaxation") table(relaxation_schema(), s.relaxation);
    else if (name == "breaking") table(breaking_schema(), s.breaking);
    else if (name == "fluid") s.fluid.enabled = true, table(fluid_schema(), s.fluid);
    else if (name == "gravity") s.gravity.enabled = true, table(gravity_schema(), s.gravity);
    else if (name == "loading") table(loading_schema(), s.loading);
    else if (name == "time") table(time_schema(), s.time);
    else if (name == "output") table(output_schema(), s.output);
    else if (name == "sweep") table(sweep_schema(), s.sweep);
    else {
      std::string msg = "unknown section";
      std::string near = nearest_name(name, section_names());
      if (near.empty() && !t)  // a key written before any section header?
        for (const auto& d : all_dotted_keys())
          if (d.size() > name.size() && d.compare(d.size() - name.size(), name.size(), name) == 0 &&
              d[d.size() - name.size() - 1] == '.') {
            near = d;
            break;
          }
      if (!near.empty()) msg += "; did you mean '" + near + "'?";
      else msg += "; sections are " + quote_list(section_names());
      c.error(key.source().begin.line > 0 ? key.source() : v.source(), name, msg);
    }
  }
  check_scene(s, c);
  if (c.diags.empty()) check_sweep(s, root, c);
  if (!c.diags.empty()) throw_sorted(std::move(c.diags));
  return s;
}

Scene parse_scene_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  auto fail = [&](const std::string& msg) -> Scene {
    throw SceneError({SceneDiagnostic{name, 0, 0, "", msg}});
  };
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return fail("is a directory, not a scene file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail("cannot open the scene file");
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) return fail("cannot read the scene file");
  const std::string text = buf.str();
  if (text.size() > (16u << 20)) return fail("larger than 16 MiB; not a scene file");
  return parse_scene_string(text, name);
}

void validate_scene(const Scene& scene) { (void)parse_scene_string(scene_to_toml(scene), "<scene>"); }

std::size_t sweep_size(const Scene& s) { return s.sweep.key.empty() ? 0 : s.sweep.values.size(); }

Scene sweep_variant(const Scene& s, std::size_t i) {
  if (i >= sweep_size(s)) throw std::out_of_range("sweep_variant: index out of range");
  Scene v = s;
  v.sweep = {};
  const std::string label = s.sweep.labels.size() == s.sweep.values.size()
                                ? s.sweep.labels[i]
                                : std::to_string(i);
  v.scene.name = s.scene.name + "-" + label;
  Ctx c{"<sweep>", "", {}, {}};
  const bool ok = std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::string>) return apply_setting(v, s.sweep.key, toml::value<std::string>(x), c);
        else return apply_setting(v, s.sweep.key, toml::value<T>(x), c);
      },
      s.sweep.values[i]);
  if (!ok) c.error({}, "sweep.key", "'" + s.sweep.key + "' is not a key that a sweep can vary");
  if (c.diags.empty()) check_scene(v, c);
  if (!c.diags.empty()) throw_sorted(std::move(c.diags));
  return v;
}

std::vector<Scene> expand_sweep(const Scene& s) {
  const std::size_t n = sweep_size(s);
  if (n == 0) return {s};
  std::vector<Scene> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(sweep_variant(s, i));
  return out;
}

}  // namespace hf
