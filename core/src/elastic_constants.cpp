#include "hydrofrac/core/elastic_constants.hpp"

#include <cmath>
#include <numbers>

#include "hydrofrac/core/lattice_builder.hpp"

namespace hf {

LatticeBlock rotated_block(real theta, real Lx, real Ly, real a, real k,
                           LatticeOrientation orientation) {
  const real R = 0.5 * std::hypot(Lx, Ly) + 3 * a;
  LatticeSpec s;
  s.orientation = orientation;
  s.spacing = a;
  s.stiffness = k;
  const index_t along = static_cast<index_t>(2 * R / a) + 2;
  const index_t across = static_cast<index_t>(2 * R / (a * 0.5 * std::numbers::sqrt3)) + 2;
  const bool columns = orientation == LatticeOrientation::columns;
  s.nx = columns ? across : along;
  s.ny = columns ? along : across;
  s.x0 = -R;
  s.y0 = -R;
  const Lattice L = build_lattice(s);
  const index_t n = L.particles.size();
  const real c = std::cos(theta), sn = std::sin(theta);
  std::vector<real> X(n), Y(n);
  std::vector<char> keep(n);
  for (index_t q = 0; q < n; ++q) {
    X[q] = c * L.particles.x[q] - sn * L.particles.y[q];
    Y[q] = sn * L.particles.x[q] + c * L.particles.y[q];
    keep[q] = std::fabs(X[q]) <= 0.5 * Lx && std::fabs(Y[q]) <= 0.5 * Ly;
  }
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<int> deg(n, 0);
    for (index_t e = 0; e < L.bonds.size(); ++e)
      if (keep[L.bonds.i[e]] && keep[L.bonds.j[e]]) ++deg[L.bonds.i[e]], ++deg[L.bonds.j[e]];
    for (index_t q = 0; q < n; ++q)
      if (keep[q] && deg[q] < 3) keep[q] = 0, changed = true;
  }
  LatticeBlock blk;
  std::vector<index_t> id(n, -1);
  index_t m = 0;
  for (index_t q = 0; q < n; ++q)
    if (keep[q]) id[q] = m++;
  blk.p.resize(m);
  for (index_t q = 0; q < n; ++q) {
    if (!keep[q]) continue;
    const index_t r = id[q];
    blk.p.x[r] = blk.p.x_prev[r] = X[q];
    blk.p.y[r] = blk.p.y_prev[r] = Y[q];
    blk.p.radius[r] = blk.p.fluid_radius[r] = 0.5 * a;
  }
  for (index_t e = 0; e < L.bonds.size(); ++e) {
    const index_t i = L.bonds.i[e], j = L.bonds.j[e];
    if (keep[i] && keep[j]) blk.b.add(id[i], id[j], a, k, 1e300);
  }
  blk.b.build_incidence(m);
  return blk;
}

StrainFit fit_strain(const std::vector<real>& X, const std::vector<real>& Y,
                     const std::vector<real>& x, const std::vector<real>& y,
                     const std::vector<index_t>& sel) {
  // Normal equations for the basis [1, X, Y], one right-hand side per displacement component.
  real S[3][3] = {}, bx[3] = {}, by[3] = {};
  for (const index_t q : sel) {
    const real v[3] = {1, X[q], Y[q]};
    const real ux = x[q] - X[q], uy = y[q] - Y[q];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) S[r][c] += v[r] * v[c];
      bx[r] += v[r] * ux;
      by[r] += v[r] * uy;
    }
  }
  const auto det = [](const real M[3][3]) {
    return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
           M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
           M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
  };
  const auto solve = [&](const real rhs[3], real out[3]) {  // Cramer's rule, 3x3
    const real d = det(S);
    for (int k = 0; k < 3; ++k) {
      real M[3][3];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) M[r][c] = (c == k) ? rhs[r] : S[r][c];
      out[k] = det(M) / d;
    }
  };
  real gx[3], gy[3];
  solve(bx, gx);
  solve(by, gy);
  return {gx[1], gy[2], 0.5 * (gx[2] + gy[1])};
}

UniaxialResult uniaxial_squeeze(const UniaxialTest& t) {
  const real a = 1;
  const real Lx = t.along_y ? 40 : 48, Ly = t.along_y ? 48 : 40;
  LatticeBlock blk =
      rotated_block(t.theta_deg * std::numbers::pi / 180, Lx, Ly, a, t.k, t.orientation);
  const std::vector<real> X = blk.p.x, Y = blk.p.y;
  MechanicsParams mp;
  mp.scheme = t.scheme;
  mp.tolerance = t.tolerance;
  mp.max_iterations = t.max_iterations;
  Mechanics m(blk.p, blk.b, mp);
  const WallSide lo_side = t.along_y ? WallSide::bottom : WallSide::left;
  const WallSide hi_side = t.along_y ? WallSide::top : WallSide::right;
  m.place_wall_at_extent(lo_side);
  m.place_wall_at_extent(hi_side);
  WallSpec lo = m.wall(lo_side), hi = m.wall(hi_side);
  const real length = hi.position - lo.position;
  lo.position += 0.5 * t.strain * length;
  hi.position -= 0.5 * t.strain * length;
  m.set_wall(lo_side, lo);
  m.set_wall(hi_side, hi);
  UniaxialResult r;
  r.relax = m.relax();
  std::vector<index_t> sel;
  for (index_t q = 0; q < blk.p.size(); ++q)
    if (std::fabs(X[q]) < 0.25 * Lx && std::fabs(Y[q]) < 0.25 * Ly) sel.push_back(q);
  r.interior = sel.size();
  if (sel.empty()) return r;
  const StrainFit g = fit_strain(X, Y, blk.p.x, blk.p.y, sel);
  StressField s;
  m.compute_stress(s);
  real sxx = 0, syy = 0, sxy = 0;
  for (const index_t q : sel) sxx += s.sxx[q], syy += s.syy[q], sxy += s.sxy[q];
  sxx /= sel.size(), syy /= sel.size(), sxy /= sel.size();
  r.s_shear = sxy;
  if (t.along_y) {
    r.E = syy / g.eyy, r.nu = -g.exx / g.eyy, r.s_load = syy, r.s_side = sxx;
  } else {
    r.E = sxx / g.exx, r.nu = -g.eyy / g.exx, r.s_load = sxx, r.s_side = syy;
  }
  return r;
}

}  // namespace hf
