// The scene-file schema: every section's keys with units, meanings, ranges and defaults
// (the defaults themselves live in scene.hpp), plus the typed value readers.
#include "scene_schema.hpp"

#include <cstdio>

namespace hf::scene_detail {

// ---------------------------------------------------------------- formatting

std::string format_real(real v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, res.ptr);
  // "1e+10" -> "1e10", "1e-07" -> "1e-7": both TOML, the second easier to read.
  const auto e = s.find('e');
  if (e != std::string::npos) {
    std::string mant = s.substr(0, e), ex = s.substr(e + 1);
    std::string sign;
    if (!ex.empty() && (ex[0] == '+' || ex[0] == '-')) {
      if (ex[0] == '-') sign = "-";
      ex.erase(0, 1);
    }
    while (ex.size() > 1 && ex[0] == '0') ex.erase(0, 1);
    s = mant + "e" + sign + ex;
  } else if (s.find('.') == std::string::npos) {
    s += ".0";
  }
  return s;
}

std::string format_string(std::string_view in) {
  std::string s = "\"";
  for (const char ch : in) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"': s += "\\\""; break;
      case '\\': s += "\\\\"; break;
      case '\n': s += "\\n"; break;
      case '\t': s += "\\t"; break;
      case '\r': s += "\\r"; break;
      case '\b': s += "\\b"; break;
      case '\f': s += "\\f"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04X", c);
          s += buf;
        } else {
          s += ch;
        }
    }
  }
  return s + "\"";
}

std::string describe_type(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "nothing";
  }
}

std::string quote_list(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) s += i + 1 == names.size() ? " or " : ", ";
    s += "'" + names[i] + "'";
  }
  return s;
}

namespace {
std::string bound(real v) {  // 0, 1, 2.5, 1e-3: bounds read better without ".0"
  if (v == std::floor(v) && std::fabs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  return format_real(v);
}
}  // namespace

std::string Range::text() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi)
    return std::string("in ") + (lo_closed ? "[" : "(") + bound(lo) + ", " + bound(hi) +
           (hi_closed ? "]" : ")");
  if (has_lo) return (lo_closed ? ">= " : "> ") + bound(lo);
  if (has_hi) return (hi_closed ? "<= " : "< ") + bound(hi);
  return "a finite number";
}

bool Range::contains(real v) const {
  if (std::isnan(v)) return false;
  if (std::isinf(v) && !allow_inf) return false;
  if (lo_closed ? v < lo : v <= lo) return false;
  if (hi_closed ? v > hi : v >= hi) return false;
  return true;
}

// ---------------------------------------------------------------- readers

bool read_real(const toml::node& n, Ctx& c, const std::string& key, const Range& r, real& out) {
  real v;
  if (const auto* f = n.as_floating_point()) v = f->get();
  else if (const auto* i = n.as_integer()) v = static_cast<real>(i->get());
  else return c.error(n.source(), key, "expected a number, got " + describe_type(n)), false;
  if (std::isnan(v)) return c.error(n.source(), key, "must be a number, got nan"), false;
  if (std::isinf(v) && !r.allow_inf)
    return c.error(n.source(), key, "must be finite, got " + format_real(v)), false;
  if (!r.contains(v))
    return c.error(n.source(), key, "must be " + r.text() + ", got " + format_real(v)), false;
  out = v;
  return true;
}

bool read_int(const toml::node& n, Ctx& c, const std::string& key, std::int64_t lo,
              std::int64_t hi, std::int64_t& out) {
  const auto* i = n.as_integer();
  if (!i) {
    std::string msg = "expected an integer, got " + describe_type(n);
    if (n.is_floating_point()) msg += " (write 100, not 100.0)";
    return c.error(n.source(), key, msg), false;
  }
  const std::int64_t v = i->get();
  if (v < lo || v > hi) {
    const std::string want = hi == INT64_MAX ? ">= " + std::to_string(lo)
                                             : "in [" + std::to_string(lo) + ", " +
                                                   std::to_string(hi) + "]";
    return c.error(n.source(), key, "must be " + want + ", got " + std::to_string(v)), false;
  }
  out = v;
  return true;
}

bool read_bool(const toml::node& n, Ctx& c, const std::string& key, bool& out) {
  const auto* b = n.as_boolean();
  if (!b) return c.error(n.source(), key, "expected true or false, got " + describe_type(n)), false;
  out = b->get();
  return true;
}

bool read_string(const toml::node& n, Ctx& c, const std::string& key, std::string& out) {
  const auto* s = n.as_string();
  if (!s) return c.error(n.source(), key, "expected a string, got " + describe_type(n)), false;
  out = s->get();
  return true;
}

bool read_name(const toml::node& n, Ctx& c, const std::string& key,
               const std::vector<std::string>& allowed, std::string& out) {
  std::string v;
  if (!read_string(n, c, key, v)) return false;
  if (std::find(allowed.begin(), allowed.end(), v) != allowed.end()) {
    out = v;
    return true;
  }
  std::string msg = "unknown value " + format_string(v) + "; allowed: " + quote_list(allowed);
  const std::string near = nearest_name(v, allowed);
  if (!near.empty()) msg += "; did you mean '" + near + "'?";
  c.error(n.source(), key, msg);
  return false;
}

void unknown_key(Ctx& c, const toml::key& k, const std::string& section,
                 const std::vector<std::string>& keys) {
  const std::string name(k.str());
  const std::string dotted = section + "." + name;
  std::string msg = "unknown key";
  const std::string near = nearest_name(name, keys);
  if (!near.empty()) {
    msg += "; did you mean '" + section + "." + near + "'?";
  } else {
    // The key of another section? ("lattice.mu" -> "fluid.mu")
    std::vector<std::string> elsewhere;
    for (const auto& d : all_dotted_keys())
      if (d.size() > name.size() && d.compare(d.size() - name.size(), name.size(), name) == 0 &&
          d[d.size() - name.size() - 1] == '.')
        elsewhere.push_back(d);
    if (!elsewhere.empty()) msg += "; did you mean '" + elsewhere.front() + "'?";
    else msg += " in [" + section + "]; its keys are " + quote_list(keys);
  }
  const auto& r = k.source().begin.line > 0 ? k.source() : toml::source_region{};
  c.error(r, dotted, msg);
}

// ---------------------------------------------------------------- schemas

const TableSchema<SceneInfo>& scene_info_schema() {
  using S = SceneInfo;
  static const TableSchema<S> t{
      "scene",
      "What this scene is.",
      {string_field(&S::name, "name", "short name, used for run directories and messages", true),
       string_field(&S::description, "description", "what the scene should show", false)}};
  return t;
}

const TableSchema<LatticeSection>& lattice_schema() {
  using S = LatticeSection;
  static const TableSchema<S> t{
      "lattice",
      "The spring lattice (SPEC.md section 2): nx particles per row, spacing a = width / nx,\n"
      "radius a/2, rows a*sqrt(3)/2 apart; springs k = sqrt(3)/2 E l (eq. 1), strength\n"
      "f_c = sigma_t a l. orientation = \"columns\" turns the lattice by 90 degrees: columns\n"
      "a*sqrt(3)/2 apart of round(H / a) particles, same a. Always present.",
      {int_field(&S::nx, "nx", "", "particles per row (>= 2), a = width / nx; the paper uses 100",
                 2, 100000),
       enum_field(&S::orientation, "orientation",
                  "rows: horizontal rows, bonds at 0 and +-60 deg (the paper's); columns: "
                  "vertical columns, bonds at 90 and +-30 deg (straight vertical cracks)"),
       real_field(&S::width, "width", "m", "box width W", positive()),
       real_field(&S::height, "height", "m",
                  "box height H (rows = round(H / (a sqrt(3)/2)); columns: round(H / a) each)",
                  positive()),
       real_field(&S::thickness, "thickness", "m", "out-of-plane thickness l", positive()),
       real_field(&S::depth, "depth", "m",
                  "depth of the box top below the surface (overburden rho_eff g depth)",
                  non_negative()),
       real_field(&S::young_modulus, "young_modulus", "Pa", "Young's modulus E", positive()),
       real_field(&S::tensile_strength, "tensile_strength", "Pa",
                  "tensile strength sigma_t (breaking strain sigma_t / (sqrt(3)/2 E))",
                  positive()),
       enum_field(&S::disorder, "disorder", "spring-strength disorder"),
       real_field(&S::disorder_spread, "disorder_spread", "-",
                  "uniform: strength f_c (1 + U(-delta, delta)), delta in [0, 1)",
                  closed_open(0, 1)),
       real_field(&S::disorder_sigma, "disorder_sigma", "-",
                  "normal: strength f_c (1 + sigma N(0,1)), sigma in [0, 1)", closed_open(0, 1)),
       int_field(&S::seed, "seed", "", "random seed of all quenched disorder (>= 0)", 0,
                 INT64_MAX),
       real_field(&S::young_modulus_spread, "young_modulus_spread", "-",
                  "per-particle E (1 + U(-s, s)), s in [0, 1); 0 = uniform", closed_open(0, 1)),
       real_field(&S::wall_stiffness_factor, "wall_stiffness_factor", "-",
                  "wall stiffness k_w / k (eq. 3)", positive()),
       real_field(&S::fluid_radius_factor, "fluid_radius_factor", "-",
                  "fluid radius r_f / r of every particle (solid fraction scales with its square)",
                  open_closed(0, 3))}};
  return t;
}

const TableSchema<RelaxationSection>& relaxation_schema() {
  using S = RelaxationSection;
  static const TableSchema<S> t{
      "relaxation",
      "Quasi-static equilibrium of the lattice after every change.",
      {bool_field(&S::enabled, "enabled", "false freezes the lattice (pure diffusion)"),
       enum_field(&S::scheme, "scheme",
                  "sor = colored Gauss-Seidel over-relaxation (the paper's), cg = conjugate gradients"),
       real_field(&S::tolerance, "tolerance", "-",
                  "converged when max |net force| / (k a) < tolerance", open_open(0, 1)),
       int_field(&S::max_iterations, "max_iterations", "",
                 "iteration limit per relaxation (not converging is an error)", 1, 1000000000),
       real_field(&S::omega, "omega", "-", "sor over-relaxation factor, in (0, 2)", open_open(0, 2)),
       real_field(&S::step_cap, "step_cap", "-",
                  "largest particle move per sor sweep, as a fraction of the radius r",
                  open_closed(0, 1))}};
  return t;
}

const TableSchema<BreakingSection>& breaking_schema() {
  using S = BreakingSection;
  static const TableSchema<S> t{
      "breaking",
      "Tensile failure of springs (force > strength); compressive springs never break.",
      {bool_field(&S::enabled, "enabled", "false: springs never break"),
       enum_field(&S::mode, "mode",
                  "single = most over-stressed spring then relax (the paper's), batch = all at once")}};
  return t;
}

const TableSchema<BoundarySide>& boundary_schema() {
  using S = BoundarySide;
  static const TableSchema<S> t{
      "boundary",
      "",
      {enum_field(&S::type, "type", "pressure boundary"),
       real_field(&S::value, "value", "Pa", "dirichlet: P at t = 0 (excess over hydrostatic)",
                  any_finite()),
       real_field(&S::ramp_rate, "ramp_rate", "Pa/s", "dirichlet: dP/dt, P(t) = value + ramp_rate t",
                  any_finite())}};
  return t;
}

namespace {
template <BoundarySide FluidSection::*M>
Field<FluidSection> side_field(const char* side) {
  Field<FluidSection> f{side, "", std::string("pressure boundary at the ") + side, {}, {}, {}};
  f.read = [](FluidSection& s, const toml::node& n, Ctx& c, const std::string& k) {
    const auto* t = n.as_table();
    if (!t) return c.error(n.source(), k, "expected a table ([" + k + "]), got " + describe_type(n));
    c.where[k] = n.source();
    read_table(*t, s.*M, boundary_schema(), c, k);
  };
  f.write = [](const FluidSection&) { return std::string(); };
  const std::string help = f.help + ": no-flow (zero flux) or dirichlet (given P)";
  f.write_table = [help](const FluidSection& s, std::string& out, const std::string& dotted) {
    write_section(s.*M, boundary_schema(), out, "[" + dotted + "]", dotted, help);
  };
  return f;
}
}  // namespace

const TableSchema<FluidSection>& fluid_schema() {
  using S = FluidSection;
  static const TableSchema<S> t{
      "fluid",
      "Pore-pressure diffusion, eq. 9, on a grid of spacing grid_ratio * a (SPEC.md sections\n"
      "3-4). Present = on. P is the pressure in excess of hydrostatic. Diffusivity\n"
      "D = K / (mu beta phi); ADI number alpha = D dt / (2 Delta^2).",
      {bool_field(&S::enabled, "enabled", "fluid on (default true when [fluid] is present)"),
       real_field(&S::mu, "mu", "Pa s", "dynamic viscosity (water 1e-3)", positive()),
       real_field(&S::beta, "beta", "1/Pa", "fluid compressibility (water 4.5e-10)", positive()),
       real_field(&S::rho_f, "rho_f", "kg/m^3", "fluid density (buoyancy under gravity)",
                  non_negative()),
       real_field(&S::grain_diameter, "grain_diameter", "m",
                  "Kozeny-Carman d: K = d^2 (1 - rho)^3 / (180 rho^2) (eq. 7)", positive()),
       real_field(&S::area_factor, "area_factor", "-",
                  "2D area fraction -> solid fraction rho (the paper: 2/3)", open_closed(0, 1)),
       real_field(&S::solid_fraction_cutoff, "solid_fraction_cutoff", "-",
                  "floor on rho in Kozeny-Carman, caps K (the paper: 0.15)", open_open(0, 1)),
       real_field(&S::grid_ratio, "grid_ratio", "-",
                  "grid spacing / lattice spacing, >= 1 (the paper: 2)", at_least(1)),
       enum_field(&S::op, "operator",
                  "diffusion operator: conservative (face K, harmonic mean) or the paper's node-K"),
       enum_field(&S::integrator, "integrator",
                  "ADI: pr = Peaceman-Rachford, be = backward-Euler splitting, rannacher = be "
                  "start-up then pr"),
       int_field(&S::rannacher_steps, "rannacher_steps", "",
                 "rannacher: backward-Euler steps after each jump", 0, 1000),
       enum_field(&S::coefficients, "coefficients",
                  "K, phi, 1 + beta P: lagged at step start or extrapolated to mid-step"),
       int_field(&S::substeps, "substeps", "", "ADI steps per coupled step, each dt / substeps", 1,
                 100000),
       real_field(&S::initial_pressure, "initial_pressure", "Pa", "P everywhere at t = 0",
                  any_finite()),
       side_field<&S::bottom>("bottom"), side_field<&S::top>("top"),
       side_field<&S::left>("left"), side_field<&S::right>("right")}};
  return t;
}

const TableSchema<Source>& source_schema() {
  using S = Source;
  Range cap = positive();
  cap.allow_inf = true;
  static const TableSchema<S> t{
      "source",
      "",
      {enum_field(&S::kind, "kind",
                  "pressure-rate: P held at min(rate t, max); volume-rate: inject rate m^3/s"),
       real_field(&S::x, "x", "m", "centre, inside [0, width]", any_finite()),
       real_field(&S::y, "y", "m", "centre, inside [0, height]", any_finite()),
       real_field(&S::radius, "radius", "m", "disc radius; 0 = the nearest grid node",
                  non_negative()),
       real_field(&S::rate, "rate", "Pa/s or m^3/s",
                  "pressure-rate: dP/dt; volume-rate: injected volume per second", any_finite()),
       real_field(&S::max, "max", "Pa", "cap on the source pressure (inf = none)", cap)}};
  return t;
}

const TableSchema<Layer>& layer_schema() {
  using S = Layer;
  static const TableSchema<S> t{
      "layer",
      "",
      {real_field(&S::y_min, "y_min", "m", "bottom of the band", any_finite()),
       real_field(&S::y_max, "y_max", "m", "top of the band (> y_min, <= height)", any_finite()),
       real_field(&S::fluid_radius_factor, "fluid_radius_factor", "-",
                  "multiplies the fluid radius of particles in the band (> 1: a seal)",
                  open_closed(0, 3)),
       real_field(&S::permeability_factor, "permeability_factor", "-",
                  "multiplies K at grid nodes in the band", positive()),
       real_field(&S::young_modulus_factor, "young_modulus_factor", "-",
                  "multiplies E of particles in the band", positive()),
       real_field(&S::strength_factor, "strength_factor", "-",
                  "multiplies the strength of springs with both ends in the band", positive())}};
  return t;
}

const TableSchema<GravitySection>& gravity_schema() {
  using S = GravitySection;
  static const TableSchema<S> t{
      "gravity",
      "Body force on particles (eqs. 17-19): sigma_v = rho_eff g depth at rest, rho_eff =\n"
      "rho_s - rho_f with fluid. Present = on.",
      {bool_field(&S::enabled, "enabled", "gravity on (default true when [gravity] is present)"),
       real_field(&S::g, "g", "m/s^2", "gravitational acceleration, towards -y", non_negative()),
       real_field(&S::rho_s, "rho_s", "kg/m^3", "solid (rock) density", positive()),
       int_field(&S::settle_steps, "settle_steps", "",
                 "coupled steps of settling under gravity before loading and sources start", 0,
                 1000000000)}};
  return t;
}

const TableSchema<LoadingSection>& loading_schema() {
  using S = LoadingSection;
  static const TableSchema<S> t{
      "loading",
      "Walls. none: fixed; extension/compression: left and right walls move out/in at\n"
      "strain_rate * W / 2 each; pure-shear: left/right out, bottom/top in, at constant area;\n"
      "uniaxial: bottom/top move in at strain_rate * H / 2, sides fixed; servo: walls hold\n"
      "stress_x / stress_y (a pair with stress 0 stays fixed); velocity: the four velocities.",
      {enum_field(&S::mode, "mode", "wall loading"),
       real_field(&S::strain_rate, "strain_rate", "1/s",
                  "extension, compression, pure-shear, uniaxial (strain per step = rate * dt)",
                  non_negative()),
       real_field(&S::stress_x, "stress_x", "Pa", "servo: compressive stress of the left/right walls",
                  non_negative()),
       real_field(&S::stress_y, "stress_y", "Pa", "servo: compressive stress of the bottom/top walls",
                  non_negative()),
       real_field(&S::velocity_left, "velocity_left", "m/s", "velocity: outward velocity", any_finite()),
       real_field(&S::velocity_right, "velocity_right", "m/s", "velocity: outward velocity",
                  any_finite()),
       real_field(&S::velocity_bottom, "velocity_bottom", "m/s", "velocity: outward velocity",
                  any_finite()),
       real_field(&S::velocity_top, "velocity_top", "m/s", "velocity: outward velocity", any_finite()),
       bool_field(&S::flush_sides, "flush_sides",
                  "walls touch every row (rows: side walls) or column (columns: top and bottom "
                  "walls); edge particles a/2 short get contact radius r + a/2"),
       real_field(&S::confining_stress, "confining_stress", "Pa",
                  "initial isotropic compression: the lattice starts shrunk by (2/3) sigma / E "
                  "about the box centre, held by the walls",
                  non_negative())}};
  return t;
}

const TableSchema<TimeSection>& time_schema() {
  using S = TimeSection;
  static const TableSchema<S> t{
      "time",
      "",
      {real_field(&S::dt, "dt", "s", "coupled time step (86400 = one day)", positive()),
       int_field(&S::steps, "steps", "", "coupled steps after settling", 0, 1000000000000)}};
  return t;
}

const TableSchema<OutputSection>& output_schema() {
  using S = OutputSection;
  static const TableSchema<S> t{
      "output",
      "Run directory contents. Positions and springs are always written; pictures are always\n"
      "drawn at the end.",
      {int_field(&S::every, "every", "steps", "snapshot every N steps (0 = only the last)", 0,
                 INT64_MAX),
       int_list_field(&S::images, "images", "steps", "steps at which PNG pictures are drawn", 0,
                      INT64_MAX),
       int_field(&S::image_every, "image_every", "steps", "and every N steps (0 = none)", 0,
                 INT64_MAX),
       int_field(&S::checkpoint_every, "checkpoint_every", "steps",
                 "checkpoint every N steps (0 = off)", 0, INT64_MAX),
       real_field(&S::checkpoint_minutes, "checkpoint_minutes", "min",
                  "and every T minutes of wall time (0 = off)", non_negative()),
       name_list_field(&S::fields, "fields",
                       "optional fields in snapshots: " + quote_list(output_field_names()),
                       output_field_names())}};
  return t;
}

namespace {
std::string format_sweep_value(const SweepValue& v) {
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* r = std::get_if<real>(&v)) return format_real(*r);
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  return format_string(std::get<std::string>(v));
}
}  // namespace

const TableSchema<SweepSection>& sweep_schema() {
  using S = SweepSection;
  Field<S> values{"values", "", "one run per value, each checked like the key itself", {}, {}, {}};
  values.read = [](S& s, const toml::node& n, Ctx& c, const std::string& k) {
    const auto* a = n.as_array();
    if (!a) return c.error(n.source(), k, "expected an array, got " + describe_type(n));
    std::vector<SweepValue> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      if (const auto* iv = e.as_integer()) out.emplace_back(iv->get());
      else if (const auto* fv = e.as_floating_point()) out.emplace_back(fv->get());
      else if (const auto* bv = e.as_boolean()) out.emplace_back(bv->get());
      else if (const auto* sv = e.as_string()) out.emplace_back(sv->get());
      else
        return c.error(e.source(), k + "[" + std::to_string(i) + "]",
                       "expected a number, boolean or string, got " + describe_type(e));
      c.where[k + "[" + std::to_string(i) + "]"] = e.source();
    }
    s.values = std::move(out);
  };
  values.write = [](const S& s) {
    std::string t = "[";
    for (std::size_t i = 0; i < s.values.size(); ++i) t += (i ? ", " : "") + format_sweep_value(s.values[i]);
    return t + "]";
  };
  Field<S> labels{"labels", "", "run names are <name>-<label> (default: the index)", {}, {}, {}};
  labels.read = [](S& s, const toml::node& n, Ctx& c, const std::string& k) {
    const auto* a = n.as_array();
    if (!a) return c.error(n.source(), k, "expected an array of strings, got " + describe_type(n));
    std::vector<std::string> out;
    bool ok = true;
    for (std::size_t i = 0; i < a->size(); ++i) {
      std::string v;
      const std::string ki = k + "[" + std::to_string(i) + "]";
      if (!read_string(*a->get(i), c, ki, v)) {
        ok = false;
        continue;
      }
      const bool safe = !v.empty() && v.size() <= 64 &&
                        std::all_of(v.begin(), v.end(), [](char ch) {
                          return std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' ||
                                 ch == '_' || ch == '.';
                        });
      if (!safe) {
        c.error(a->get(i)->source(), ki, "a label is 1-64 letters, digits, '-', '_' or '.'");
        ok = false;
      } else if (std::find(out.begin(), out.end(), v) != out.end()) {
        c.error(a->get(i)->source(), ki, "label '" + v + "' is used twice");
        ok = false;
      } else {
        out.push_back(v);
      }
    }
    if (ok) s.labels = std::move(out);
  };
  labels.write = [](const S& s) {
    std::string t = "[";
    for (std::size_t i = 0; i < s.labels.size(); ++i) t += (i ? ", " : "") + format_string(s.labels[i]);
    return t + "]";
  };
  static const TableSchema<S> t{
      "sweep",
      "A family of runs: run i is this scene with `key` set to values[i] (any key of a plain\n"
      "section, e.g. \"lattice.fluid_radius_factor\" or \"loading.stress_y\").",
      {string_field(&S::key, "key", "dotted key that varies; \"\" = no sweep", false),
       std::move(values), std::move(labels)}};
  return t;
}

// ---------------------------------------------------------------- registry

namespace {
struct SectionSetter {
  std::string name;
  std::vector<std::string> keys;
  std::function<bool(Scene&, const std::string&, const toml::node&, Ctx&)> set;
};

template <class S>
SectionSetter setter(const std::string& name, const TableSchema<S>& schema, S Scene::*m) {
  return {name, schema.keys(),
          [&schema, m, name](Scene& s, const std::string& key, const toml::node& v, Ctx& c) {
            for (const auto& f : schema.fields)
              if (f.key == key && !f.write_table) return f.read(s.*m, v, c, name + "." + key), true;
            return false;
          }};
}

template <BoundarySide FluidSection::*M>
SectionSetter side_setter(const std::string& name) {
  return {name, boundary_schema().keys(),
          [name](Scene& s, const std::string& key, const toml::node& v, Ctx& c) {
            for (const auto& f : boundary_schema().fields)
              if (f.key == key) return f.read(s.fluid.*M, v, c, name + "." + key), true;
            return false;
          }};
}

const std::vector<SectionSetter>& setters() {
  static const std::vector<SectionSetter> s{
      setter("lattice", lattice_schema(), &Scene::lattice),
      setter("relaxation", relaxation_schema(), &Scene::relaxation),
      setter("breaking", breaking_schema(), &Scene::breaking),
      setter("fluid", fluid_schema(), &Scene::fluid),
      side_setter<&FluidSection::bottom>("fluid.bottom"),
      side_setter<&FluidSection::top>("fluid.top"),
      side_setter<&FluidSection::left>("fluid.left"),
      side_setter<&FluidSection::right>("fluid.right"),
      setter("gravity", gravity_schema(), &Scene::gravity),
      setter("loading", loading_schema(), &Scene::loading),
      setter("time", time_schema(), &Scene::time),
      setter("output", output_schema(), &Scene::output)};
  return s;
}
}  // namespace

bool apply_setting(Scene& s, const std::string& dotted, const toml::node& value, Ctx& c) {
  const auto cut = dotted.rfind('.');
  if (cut == std::string::npos) return false;
  const std::string section = dotted.substr(0, cut), key = dotted.substr(cut + 1);
  for (const auto& st : setters())
    if (st.name == section) return st.set(s, key, value, c);
  return false;
}

const std::vector<std::string>& section_names() {
  static const std::vector<std::string> n{"scene", "lattice", "relaxation", "breaking",
                                          "fluid", "source",  "layer",      "gravity",
                                          "loading", "time",  "output",     "sweep"};
  return n;
}

const std::vector<std::string>& all_dotted_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    auto add = [&k](const std::string& sec, const std::vector<std::string>& ks) {
      for (const auto& x : ks) k.push_back(sec + "." + x);
    };
    add("scene", scene_info_schema().keys());
    for (const auto& st : setters()) add(st.name, st.keys);
    add("source", source_schema().keys());
    add("layer", layer_schema().keys());
    add("sweep", sweep_schema().keys());
    return k;
  }();
  return keys;
}

// ---------------------------------------------------------------- printing helpers

void write_comment(std::string& out, const std::string& text) {
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto end = text.find('\n', start);
    const std::string line = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    out += line.empty() ? "#\n" : "# " + line + "\n";
    if (end == std::string::npos) break;
    start = end + 1;
  }
}

void write_key_line(std::string& out, const std::string& key, const std::string& value,
                    const std::string& unit, const std::string& help) {
  std::string line = key + " = " + value;
  constexpr std::size_t column = 36;
  line += line.size() < column ? std::string(column - line.size(), ' ') : std::string("  ");
  line += "# ";
  if (!unit.empty()) line += "[" + unit + "] ";
  line += help;
  out += line + "\n";
}

}  // namespace hf::scene_detail
