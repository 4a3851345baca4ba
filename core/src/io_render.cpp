#include <algorithm>
#include <cstdio>
#include <limits>

#include "hydrofrac/core/io/bitmap_font.hpp"
#include "hydrofrac/core/io/png_file.hpp"
#include "hydrofrac/core/io/render.hpp"
#include "hydrofrac/core/lattice_builder.hpp"

namespace hf::io {

namespace {

constexpr Rgb frame_colour{110, 110, 110}, text_colour{25, 25, 25}, empty_colour{235, 235, 235};
constexpr int bar_gap = 28, bar_width = 22;

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

struct Range {
  double lo, hi;
  int exponent;  // labels show value / 10^exponent
};

Range colour_range(const ImageOptions& o, const double* v, std::size_t n) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t k = 0; k < n; ++k)
    if (std::isfinite(v[k])) lo = std::min(lo, v[k]), hi = std::max(hi, v[k]);
  if (!(lo <= hi)) lo = 0, hi = 1;
  if (o.colormap == Colormap::diverging) {
    const double m = std::max(std::abs(lo), std::abs(hi));
    lo = -m;
    hi = m;
  }
  if (std::isfinite(o.vmin)) lo = o.vmin;
  if (std::isfinite(o.vmax)) hi = o.vmax;
  if (!(hi > lo)) {
    const double d = std::max(1e-300, std::abs(lo) * 1e-6);
    lo -= d;
    hi += d;
  }
  const double m = std::max(std::abs(lo), std::abs(hi));
  int e = 0;
  if (m >= 1e4 || m < 1e-2) e = 3 * static_cast<int>(std::floor(std::log10(m) / 3));
  return {lo, hi, e};
}

PlotLayout make_layout(const ImageOptions& o, double x0, double y0, double w, double h, int right) {
  PlotLayout L;
  L.x0 = std::isfinite(o.x0) ? o.x0 : x0;
  L.y0 = std::isfinite(o.y0) ? o.y0 : y0;
  L.width = std::isfinite(o.width) ? o.width : w;
  L.height = std::isfinite(o.height) ? o.height : h;
  if (!(L.width > 0) || !(L.height > 0)) L.width = L.height = 1;
  L.left = 24;
  L.top = o.title.empty() ? 24 : 56;
  L.plot_w = std::max(16, o.plot_width);
  L.plot_h = std::max(16, static_cast<int>(std::lround(L.plot_w * L.height / L.width)));
  L.image_w = L.left + L.plot_w + right;
  L.image_h = L.top + L.plot_h + (o.scale_bar ? 64 : 24);
  return L;
}

int tick_label_width(const Range& r) {
  int w = 0;
  const double s = std::pow(10.0, -r.exponent);
  for (double t : nice_ticks(r.lo, r.hi))
    w = std::max(w, Canvas::text_width(fmt("%g", t * s + 0.0), 2));
  return w;
}

std::string bar_label(const ImageOptions& o, const Range& r) {
  std::string label = o.label;
  if (r.exponent != 0) label += (label.empty() ? "x1e" : "  x1e") + std::to_string(r.exponent);
  return label;
}

// Colour bar, tick labels, then the label written upwards beside them.
int colour_bar_margin(const ImageOptions& o, const Range& r) {
  (void)o;
  return bar_gap + bar_width + 9 + tick_label_width(r) + 12 + 2 * (glyph_height + glyph_descent) +
         16;
}

void draw_title(Canvas& c, const ImageOptions& o) {
  if (o.title.empty()) return;
  const int scale = Canvas::text_width(o.title, 3) <= c.width() - 8 ? 3 : 2;  // long titles fit
  c.text(c.width() / 2, 16, o.title, text_colour, scale, Align::centre);
}

void draw_frame(Canvas& c, const PlotLayout& L) {
  c.rect_outline(L.left - 1, L.top - 1, L.left + L.plot_w + 1, L.top + L.plot_h + 1, frame_colour);
}

void draw_scale_bar(Canvas& c, const ImageOptions& o, const PlotLayout& L) {
  if (!o.scale_bar) return;
  const double len = nice_length(0.2 * L.width);
  const double px = len * L.scale();
  const int x0 = L.left, y = L.top + L.plot_h + 22;
  c.fill_rect(x0, y, x0 + static_cast<int>(std::lround(px)), y + 5, text_colour);
  c.fill_rect(x0, y - 4, x0 + 2, y + 9, text_colour);
  c.fill_rect(x0 + static_cast<int>(std::lround(px)) - 2, y - 4,
              x0 + static_cast<int>(std::lround(px)), y + 9, text_colour);
  c.text(x0 + static_cast<int>(px / 2), y + 16, length_label(len), text_colour, 2, Align::centre);
}

void draw_colour_bar(Canvas& c, const ImageOptions& o, const PlotLayout& L, const Range& r) {
  const int x0 = L.left + L.plot_w + bar_gap;
  const int y0 = L.top, y1 = L.top + L.plot_h;
  for (int y = y0; y < y1; ++y) {
    const double t = 1.0 - (y + 0.5 - y0) / (y1 - y0);
    c.fill_rect(x0, y, x0 + bar_width, y + 1, map_colour(o.colormap, t));
  }
  c.rect_outline(x0 - 1, y0 - 1, x0 + bar_width + 1, y1 + 1, frame_colour);
  const double s = std::pow(10.0, -r.exponent);
  for (double t : nice_ticks(r.lo, r.hi)) {
    const int y = static_cast<int>(std::lround(y1 - (t - r.lo) / (r.hi - r.lo) * (y1 - y0)));
    c.fill_rect(x0 + bar_width, y, x0 + bar_width + 5, y + 1, text_colour);
    c.text(x0 + bar_width + 9, y - Canvas::text_height(2) / 2, fmt("%g", t * s + 0.0), text_colour,
           2);
  }
  c.text_up(x0 + bar_width + 9 + tick_label_width(r) + 12, (y0 + y1) / 2, bar_label(o, r),
            text_colour, 2);
}

// The face shared by the two particles of a bond: perpendicular to it, through its midpoint,
// a/sqrt(3) long (the Voronoi edge of the triangular lattice).
void draw_cracks(Canvas& c, const PlotLayout& L, const ParticleStore& p, const BondStore& b,
                 double width_px) {
  for (index_t e = 0; e < b.size(); ++e) {
    if (!b.broken[e]) continue;
    const double xi = p.x[b.i[e]], yi = p.y[b.i[e]], xj = p.x[b.j[e]], yj = p.y[b.j[e]];
    const double mx = 0.5 * (xi + xj), my = 0.5 * (yi + yj);
    const double dx = xj - xi, dy = yj - yi, d = std::hypot(dx, dy);
    if (!(d > 0)) continue;
    const double half = 0.5 * b.rest[e] / std::sqrt(3.0);
    const double nx = -dy / d * half, ny = dx / d * half;
    c.line(L.px(mx - nx), L.py(my - ny), L.px(mx + nx), L.py(my + ny), width_px, crack_colour);
  }
}

double typical_radius(const ParticleStore& p) {
  if (p.size() == 0) return 1;
  std::vector<double> r(p.radius);
  std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
  return r[r.size() / 2];
}

void box_of(const ParticleStore& p, double& x0, double& y0, double& w, double& h) {
  if (p.size() == 0) {
    x0 = y0 = 0;
    w = h = 1;
    return;
  }
  const Extent e = lattice_extent(p);
  x0 = e.xmin;
  y0 = e.ymin;
  w = e.xmax - e.xmin;
  h = e.ymax - e.ymin;
}

void legend(Canvas& c, const PlotLayout& L) {
  const int x = L.left + L.plot_w + 24;
  int y = L.top + 8;
  const Rgb cols[2] = {intact_colour, broken_colour};
  const char* names[2] = {"intact", "broken bond"};
  for (int k = 0; k < 2; ++k) {
    c.disc(x + 8, y + 7, 7, cols[k]);
    c.text(x + 22, y, names[k], text_colour, 2);
    y += 26;
  }
  c.line(x + 8, y, x + 8, y + 14, 3, crack_colour);
  c.text(x + 22, y, "crack", text_colour, 2);
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi) {
  if (!(hi > lo)) return {lo};
  const double span = hi - lo;
  double step = std::pow(10.0, std::floor(std::log10(span)));
  for (double m : {5.0, 2.0, 1.0, 0.5, 0.2, 0.1}) {
    const double s = step * m;
    if (span / s >= 4.0) {
      step = s;
      break;
    }
  }
  std::vector<double> t;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * span; v += step)
    t.push_back(std::abs(v) < 1e-12 * span ? 0.0 : v);
  return t;
}

double nice_length(double target) {
  if (!(target > 0)) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= target * 1.0000001) return m * p;
  return p;
}

std::string length_label(double m) {
  if (m >= 1000) return fmt("%g km", m / 1000);
  if (m >= 0.1) return fmt("%g m", m);
  if (m >= 1e-3) return fmt("%g mm", m * 1e3);
  return fmt("%g um", m * 1e6);
}

Canvas draw_fracture(const ParticleStore& p, const BondStore& b, const ImageOptions& o,
                     PlotLayout* out) {
  double x0, y0, w, h;
  box_of(p, x0, y0, w, h);
  const int right = 24 + 22 + Canvas::text_width("broken bond", 2) + 20;
  const PlotLayout L = make_layout(o, x0, y0, w, h, right);
  Canvas c(L.image_w, L.image_h);
  draw_title(c, o);
  // Discs at the lattice radius: edge particles with a larger wall-contact radius
  // (loading.flush_sides) are drawn like the others.
  const double rdraw = typical_radius(p);
  for (index_t k = 0; k < p.size(); ++k)
    c.disc(L.px(p.x[k]), L.py(p.y[k]), std::min<double>(p.radius[k], rdraw) * L.scale(),
           (p.flags[k] & particle_has_broken) ? broken_colour : intact_colour);
  if (o.show_cracks) draw_cracks(c, L, p, b, std::max(1.5, 0.22 * typical_radius(p) * L.scale()));
  draw_frame(c, L);
  legend(c, L);
  draw_scale_bar(c, o, L);
  if (out) *out = L;
  return c;
}

Canvas draw_particle_field(const ParticleStore& p, const double* field, const BondStore* bonds,
                           const ImageOptions& o, PlotLayout* out) {
  double x0, y0, w, h;
  box_of(p, x0, y0, w, h);
  const Range r = colour_range(o, field, static_cast<std::size_t>(p.size()));
  const PlotLayout L = make_layout(o, x0, y0, w, h, colour_bar_margin(o, r));
  Canvas c(L.image_w, L.image_h);
  draw_title(c, o);
  const double rdraw = typical_radius(p);
  for (index_t k = 0; k < p.size(); ++k)
    c.disc(L.px(p.x[k]), L.py(p.y[k]), std::min<double>(p.radius[k], rdraw) * L.scale(),
           map_colour(o.colormap, (field[k] - r.lo) / (r.hi - r.lo)));
  if (bonds && o.show_cracks)
    draw_cracks(c, L, p, *bonds, std::max(1.2, 0.15 * typical_radius(p) * L.scale()));
  draw_frame(c, L);
  draw_colour_bar(c, o, L, r);
  draw_scale_bar(c, o, L);
  if (out) *out = L;
  return c;
}

Canvas draw_grid_field(const PressureGrid& g, const double* field, const ParticleStore* p,
                       const BondStore* bonds, const ImageOptions& o, PlotLayout* out) {
  const double gw = (g.nx() - 1) * g.spacing(), gh = (g.ny() - 1) * g.spacing();
  const Range r = colour_range(o, field, static_cast<std::size_t>(g.size()));
  const PlotLayout L = make_layout(o, g.x0(), g.y0(), gw, gh, colour_bar_margin(o, r));
  Canvas c(L.image_w, L.image_h);
  draw_title(c, o);
  const double inv = 1.0 / g.spacing();
  for (int py = L.top; py < L.top + L.plot_h; ++py)
    for (int px = L.left; px < L.left + L.plot_w; ++px) {
      const double x = L.x0 + (px + 0.5 - L.left) / L.scale();
      const double y = L.y0 + (L.top + L.plot_h - (py + 0.5)) / L.scale();
      const double u = (x - g.x0()) * inv, v = (y - g.y0()) * inv;
      if (u < 0 || v < 0 || u > g.nx() - 1 || v > g.ny() - 1) {
        c.set(px, py, empty_colour);
        continue;
      }
      const int i = std::min(static_cast<int>(u), g.nx() - 2),
                j = std::min(static_cast<int>(v), g.ny() - 2);
      const double fu = u - i, fv = v - j;
      const double val =
          (1 - fu) * (1 - fv) * field[g.node(i, j)] + fu * (1 - fv) * field[g.node(i + 1, j)] +
          (1 - fu) * fv * field[g.node(i, j + 1)] + fu * fv * field[g.node(i + 1, j + 1)];
      c.set(px, py, map_colour(o.colormap, (val - r.lo) / (r.hi - r.lo)));
    }
  if (p && bonds && o.show_cracks)
    draw_cracks(c, L, *p, *bonds, std::max(1.2, 0.15 * typical_radius(*p) * L.scale()));
  draw_frame(c, L);
  draw_colour_bar(c, o, L, r);
  draw_scale_bar(c, o, L);
  if (out) *out = L;
  return c;
}

void render_fracture_png(const std::filesystem::path& path, const ParticleStore& p,
                         const BondStore& b, const ImageOptions& o) {
  write_png(path, draw_fracture(p, b, o));
}
void render_particle_field_png(const std::filesystem::path& path, const ParticleStore& p,
                               const double* field, const BondStore* bonds, const ImageOptions& o) {
  write_png(path, draw_particle_field(p, field, bonds, o));
}
void render_grid_field_png(const std::filesystem::path& path, const PressureGrid& g,
                           const double* field, const ParticleStore* p, const BondStore* bonds,
                           const ImageOptions& o) {
  write_png(path, draw_grid_field(g, field, p, bonds, o));
}

}  // namespace hf::io
