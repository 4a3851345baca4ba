// Pore-pressure diffusion, eq. (9), on the grid: lagged coefficients (face conductances with
// harmonic-mean permeability, capacity phi*beta, explicit source and advection terms) and
// the ADI half steps, each a batch of tridiagonal lines solved by a fused lockstep Thomas
// sweep. The host orchestration (boundary values, schemes, checks) is core/pressure_solver.
//
// Semi-discrete form at node n with control area V = wx*wy*dx^2 (w = 1/2 on an edge):
//   phi beta dP/dt = (1/wx) [t_e (P_e - P) - t_w (P - P_w)] + (1/wy) [t_n (P_n - P) - ...] + S
//   t_face = (1 + beta Pbar) K_h / (mu dx^2),  K_h = 2 K_a K_b / (K_a + K_b)   (eq. 9)
//   S = Q/V - (1 + beta P) div u_s - phi beta u_s . grad P                     (eq. 9)
// A face outside the grid carries no flux (true no-flow side); summed over V the fluxes
// telescope, so sum V phi beta P changes only by boundary and source fluxes.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "hydrofrac/exec/exec.hpp"
#include "hydrofrac/kernels/simd4.hpp"
#include "hydrofrac/kernels/thomas.hpp"
#include "hydrofrac/kernels/views.hpp"

namespace hf {

// Codes in the per-node `fixed` array: 0 = free; c > 0 = P held at FixedValues::v[c].
// The host assigns 1..4 to the Dirichlet sides west, east, south, north and 5.. to sources.
inline constexpr int max_fixed_codes = 16;
template <class T>
struct FixedValues {
  T v[max_fixed_codes] = {};
};

// Lagged coefficients of one step (all node-sized arrays, row-major like the grid).
//   t_x[n]: face between n and n+1 along x (0 on the last column) [1/(Pa s)] ... in units of
//           (1+beta P) K / (mu dx^2); with node_k, the node's own value instead.
//   t_y[n]: face between n and n+nx along y (0 on the last row), likewise.
//           (node_k: t_x = t_y = the node's value everywhere; outer faces are skipped.)
//   rc[n] = 1 / (phi beta) [Pa];  src[n] = S / (phi beta) [Pa/s];  fixed[n]: codes above.
template <class T>
struct PressureCoeffViewT {
  T* t_x = nullptr;
  T* t_y = nullptr;
  T* rc = nullptr;
  T* src = nullptr;
  const std::uint8_t* fixed = nullptr;
  index_t nx = 0, ny = 0;
  bool node_k = false;  // legacy operator K lap(P) with the node's own K (App. A)
};
using PressureCoeffView = PressureCoeffViewT<real>;

template <class T>
struct PressureCoeffParams {
  T mu = T(1e-3);     // viscosity [Pa s]
  T beta = T(4.5e-10);  // fluid compressibility [1/Pa]
  bool node_k = false;
  bool solid_velocity = true;  // use vsx/vsy (when non-null) in the source and advection
};

namespace detail {

template <class T>
struct CoeffConsts {
  T inv_mu_dx2, beta, inv_dx;
  bool node_k, vel, inj;
};

// The coefficients of one node from its own and its neighbours' values; a missing
// neighbour (has_* false) must be passed as the node's own value.
template <bool NodeK, bool Vel, bool Inj, class T>
inline void coeff_node(const CoeffConsts<T>& k, T P, T K, T phi, T Pe, T Pw, T Pn, T Ps, T Ke,
                       T Kn, bool has_e, bool has_w, bool has_n, bool has_s, T inj, T ux,
                       T uy, T vxe, T vxw, T vyn, T vys, T& tx, T& ty, T& rc_out, T& src) {
  const T m = T(1) + k.beta * P;
  if constexpr (NodeK) {
    const T t = m * K * k.inv_mu_dx2;  // both faces of a node use it (sweeps skip outer faces)
    tx = t;
    ty = t;
  } else {
    const T se = K + Ke, sn = K + Kn;
    const T khe = se > T(0) ? T(2) * K * Ke / se : T(0);
    const T khn = sn > T(0) ? T(2) * K * Kn / sn : T(0);
    tx = has_e ? (T(1) + k.beta * T(0.5) * (P + Pe)) * khe * k.inv_mu_dx2 : T(0);
    ty = has_n ? (T(1) + k.beta * T(0.5) * (P + Pn)) * khn * k.inv_mu_dx2 : T(0);
  }
  const T rc = T(1) / (phi * k.beta);
  rc_out = rc;
  T s = Inj ? inj * rc : T(0);
  if constexpr (Vel) {
    const T fx = (has_e && has_w) ? T(0.5) : T(1), fy = (has_n && has_s) ? T(0.5) : T(1);
    const T div = ((vxe - vxw) * fx + (vyn - vys) * fy) * k.inv_dx;
    // First-order upwind advection (one-sided where the upwind node is missing).
    const T dpx = ux > T(0) ? (has_w ? P - Pw : Pe - P) : (has_e ? Pe - P : P - Pw);
    const T dpy = uy > T(0) ? (has_s ? P - Ps : Pn - P) : (has_n ? Pn - P : P - Ps);
    s += -m * div * rc - (ux * dpx + uy * dpy) * k.inv_dx;  // eq. 9
  }
  src = s;
}

}  // namespace detail

namespace detail {

template <class T>
inline CoeffConsts<T> coeff_consts(const GridViewT<T>& g, const PressureCoeffParams<T>& p,
                                   const T* injection) {
  return {T(1) / (p.mu * g.dx * g.dx), p.beta, T(1) / g.dx, p.node_k,
          p.solid_velocity && g.vsx != nullptr && g.vsy != nullptr, injection != nullptr};
}

// Calls f(node_k, vel, inj) with the three flags of k as std::bool_constant tags.
template <class T, class F>
inline void with_coeff_flags(const CoeffConsts<T>& k, F&& f) {
  using yes = std::true_type;
  using no = std::false_type;
  auto with_inj = [&](auto nk, auto vel) {
    if (k.inj) f(nk, vel, yes{});
    else f(nk, vel, no{});
  };
  auto with_vel = [&](auto nk) {
    if (k.vel) with_inj(nk, yes{});
    else with_inj(nk, no{});
  };
  if (k.node_k) with_vel(yes{});
  else with_vel(no{});
}

// The coefficients of row j (the interior of the row one vectorised loop).
template <bool NodeK, bool Vel, bool Inj, class T>
inline void coefficient_row(const GridViewT<T>& g, const CoeffConsts<T>& k, const T* injection,
                            const PressureCoeffViewT<T>& c, index_t j) {
  const index_t nx = g.nx, ny = g.ny;
  const std::ptrdiff_t r = static_cast<std::ptrdiff_t>(j) * nx;
  const bool has_n = j + 1 < ny, has_s = j > 0;
  const std::ptrdiff_t rn = has_n ? r + nx : r, rs = has_s ? r - nx : r;
  const T* __restrict P = g.P + r;
  const T* __restrict PN = g.P + rn;
  const T* __restrict PS = g.P + rs;
  const T* __restrict K = g.permeability + r;
  const T* __restrict KN = g.permeability + rn;
  const T* __restrict phi = g.porosity + r;
  const T* __restrict inj = Inj ? injection + r : g.P + r;  // read only with Inj
  const T* __restrict vx = Vel ? g.vsx + r : g.P + r;       // read only with Vel
  const T* __restrict vy = Vel ? g.vsy + r : g.P + r;
  const T* __restrict vyN = Vel ? g.vsy + rn : g.P + r;
  const T* __restrict vyS = Vel ? g.vsy + rs : g.P + r;
  T* __restrict tx = c.t_x + r;
  T* __restrict ty = c.t_y + r;
  T* __restrict rcp = c.rc + r;
  T* __restrict src = c.src + r;
  auto edge = [&](index_t i) {
    const bool has_e = i + 1 < nx, has_w = i > 0;
    const index_t e = has_e ? i + 1 : i, w = has_w ? i - 1 : i;
    coeff_node<NodeK, Vel, Inj>(k, P[i], K[i], phi[i], P[e], P[w], PN[i], PS[i], K[e], KN[i],
                                has_e, has_w, has_n, has_s, inj[i], vx[i], vy[i], vx[e], vx[w],
                                vyN[i], vyS[i], tx[i], ty[i], rcp[i], src[i]);
  };
  edge(0);
#pragma omp simd
  for (index_t i = 1; i < nx - 1; ++i) {
    T a, b, cc, d;
    coeff_node<NodeK, Vel, Inj>(k, P[i], K[i], phi[i], P[i + 1], P[i - 1], PN[i], PS[i],
                                K[i + 1], KN[i], true, true, has_n, has_s, inj[i], vx[i], vy[i],
                                vx[i + 1], vx[i - 1], vyN[i], vyS[i], a, b, cc, d);
    tx[i] = a; ty[i] = b; rcp[i] = cc; src[i] = d;
  }
  if (nx > 1) edge(nx - 1);
}

}  // namespace detail

// Fills the lagged coefficients from the grid's P, porosity, permeability and (optional)
// vsx, vsy at the start of a step. `injection` (nullable) is Q/V per node [1/s].
// Rows run in parallel; the interior of a row is one vectorised loop.
template <class Space, class T>
void pressure_coefficients(Space space, GridViewT<T> g, PressureCoeffParams<T> p,
                           const T* injection, PressureCoeffViewT<T> c) {
  const detail::CoeffConsts<T> k = detail::coeff_consts(g, p, injection);
  if constexpr (std::is_same_v<Space, Threads>)
    space.min_parallel =
        static_cast<long long>(g.nx) * g.ny >= space.min_parallel ? 0 : g.ny + 1;
  detail::with_coeff_flags(k, [&](auto nk, auto vel, auto inj) {
    constexpr bool NodeK = decltype(nk)::value, Vel = decltype(vel)::value,
                   Inj = decltype(inj)::value;
    parallel_for(space, g.ny, [=](index_t j) {
      detail::coefficient_row<NodeK, Vel, Inj>(g, k, injection, c, j);
    });
  });
}

// One ADI half step as a batch of lines (x: lines are rows; y: lines are columns):
//   P_out - h L_along P_out = P_in + theta h L_across P_in + hs * src,   fixed nodes held
// at the value p_out holds there on entry (set_held_values writes it).
// Peaceman-Rachford: h = dt/2, theta = 1, hs = dt/2 in both half steps. Backward-Euler
// splitting: h = dt, theta = 0, hs = dt in x and 0 in y. P_out must not alias P_in.
template <class T>
struct AdiSweepT {
  const T* p_in = nullptr;
  T* p_out = nullptr;
  const T* t_along = nullptr;   // face conductance to the next element of a line
  const T* t_across = nullptr;  // face conductance to the next line
  const T* rc = nullptr;
  const T* src = nullptr;
  const std::uint8_t* fixed = nullptr;
  index_t count = 0, length = 0;           // lines, unknowns per line
  std::ptrdiff_t line_stride = 0, elem_stride = 0;
  T h = 0, theta = 0, hs = 0;
  bool node_k = false;
};

// Values from one of a separate-line group's scratch arrays to the next: the length rounded up
// to whole runs of 8 values (a 64-byte cache line of doubles), and to an odd number of them, so
// that the 3 W arrays, read at the same element together (adi_separate_solve_simd4's 4 x 4
// blocks), start in distinct sets of a 64-set cache. With a pitch of whole 4 KiB (lines of 512
// or 4096) they all fell into one set, which eight lines in lockstep (24 arrays) overflowed:
// 1.39-1.59x slower at W = 8 on the Zen 5 VM (23 December; W = 4, 12 arrays, as fast either
// way).
constexpr std::ptrdiff_t adi_separate_pitch(index_t length) {
  const std::ptrdiff_t lines = (static_cast<std::ptrdiff_t>(length) + 7) / 8;
  return 8 * (lines | 1);
}

// Scratch adi_half_step<W> needs for the sweep `s` split into `slots` work items: for
// adjacent lines (line_stride == 1, the y sweep) one eliminated coefficient per unknown
// plus two values per line (the e/pivot of either end's elimination; the eliminated
// right-hand side is kept in p_out); for separate lines (the x sweep) 3 * W *
// adi_separate_pitch(length) values per item (the row entries of W lines, which the
// elimination then overwrites, kept out of the strided grid arrays).
template <int W>
constexpr std::ptrdiff_t adi_scratch_size(index_t count, index_t length,
                                          std::ptrdiff_t line_stride, index_t slots) {
  return line_stride == 1
             ? static_cast<std::ptrdiff_t>(count) * (length + 2)
             : 3 * W * adi_separate_pitch(length) * (slots > 1 ? slots : 1);
}
template <int W, class T>
constexpr std::ptrdiff_t adi_scratch_size(const AdiSweepT<T>& s, index_t slots) {
  return adi_scratch_size<W>(s.count, s.length, s.line_stride, slots);
}

namespace detail {

// Row k of a line, in M-matrix form
//   -aw x[k-1] + (ex + aw + ae) x[k] - ae x[k+1] = rh,   aw, ae >= 0, ex = 1,
// held rows: aw = ae = 0, ex = 1, rh = the value p_out holds on entry. The elimination keeps
// the diagonal excess apart (pivot = e + ae, e = ex + aw * e_prev / pivot_prev >= ex): no
// pivot is formed by cancellation, so lines with no-flow ends stay exact at any alpha (even
// alpha * eps > 1).
template <class T>
struct AdiEntries {
  T rh, ae, aw;
};

// A line's factor of the explicit (across) term, theta / w_across, and the masks of a
// missing neighbour line (the sweep's first and last lines).
template <class T>
struct AcrossMask {
  T fac, fn, fs;
  std::ptrdiff_t on, os;
};
template <class T>
inline AcrossMask<T> across_mask(const AdiSweepT<T>& s, index_t line, std::ptrdiff_t ls) {
  const bool has_s = line > 0, has_n = line < s.count - 1;
  return {s.theta * ((has_s && has_n) ? T(1) : T(2)), has_n ? T(1) : T(0),
          has_s ? T(1) : T(0), has_n ? ls : 0, has_s ? ls : 0};
}

// The entries of node n (First, Last: the first or last element of its line; Edge: its
// line's across neighbours may be missing, masked by m). `held_value` is p_out[n] on entry.
// ls: offset to the next line; wofs / sofs: offset of the west / south face conductance
// (0 for node-K, which reads the node's own value).
template <bool First, bool Last, bool Edge, class T>
inline AdiEntries<T> adi_entries(const AdiSweepT<T>& s, std::ptrdiff_t n, T held_value,
                                 const AcrossMask<T>& m, std::ptrdiff_t ls, std::ptrdiff_t wofs,
                                 std::ptrdiff_t sofs, T nk) {
  constexpr T inv_wa = (First || Last) ? T(2) : T(1);
  const T* __restrict pin = s.p_in;
  const T* __restrict ta = s.t_along;
  const T* __restrict tc = s.t_across;
  const T p = pin[n];
  T across;
  if constexpr (Edge) {
    const T tn = m.fn * tc[n];
    const T ts = m.fs * (nk * tc[n] + (T(1) - nk) * tc[n - m.os]);
    across = tn * (pin[n + m.on] - p) - ts * (p - pin[n - m.os]);
  } else {
    const T ts = tc[n - sofs];
    across = tc[n] * (pin[n + ls] - p) - ts * (p - pin[n - ls]);
  }
  const T hr = s.h * s.rc[n];
  const bool held = s.fixed[n] != 0;
  // Formed whether held or not: GCC 12 does not vectorise a loop that reads m.fac or s.hs
  // only where a lane is not held (a masked load from one address; the y sweep ran scalar).
  const T free_rh = p + m.fac * hr * across + s.hs * s.src[n];
  const T rh = held ? held_value : free_rh;
  const T te = Last ? T(0) : ta[n];
  T tw = T(0);
  if constexpr (!First) tw = ta[n - wofs];
  const T ae = held ? T(0) : hr * inv_wa * te;
  const T aw = held ? T(0) : hr * inv_wa * tw;
  return {rh, ae, aw};
}

// One row of the elimination (both orders): from the row's entries and the row before's
// e/pivot gp_prev and eliminated rhs dp (First: no row before, e = 1, r = rh), the row's
// eliminated upper diagonal c, e/pivot gp and eliminated rhs d.
template <bool First, class T>
inline void adi_eliminate(const AdiEntries<T>& a, T gp_prev, T dp, T& c, T& gp, T& d) {
  T e = T(1), r = a.rh;
  if constexpr (!First) {
    e = T(1) + a.aw * gp_prev;
    r = a.rh + a.aw * dp;
  }
  const T inv = T(1) / (e + a.ae);
  c = a.ae * inv;
  gp = e * inv;
  d = r * inv;
}

// Adjacent lines (line_stride == 1, the y sweep): lines l0 .. l0+nw-1 eliminated together,
// row by row, each row one unit-stride vectorised loop over the lines (streams like
// STREAM). The elimination runs from both ends of the lines towards the meet row m
// (tridiag_meet_row; a twisted factorisation): rows 0 .. m-1 from row 0 down (Up = false) and
// rows length-1 .. m+1 from the last row up (Up = true), each from the entries of
// adi_entries, the upward one with the roles of aw and ae swapped. Then row m from both
// eliminated neighbours (meet), then the back substitution outwards from it (substitute).
// The elimination runs along each row forwards in both directions: backwards (along_row<true>)
// GCC 12 does not vectorise it (the held flags are bytes among doubles: "multiple types with
// negative step"); scalar, the upper half took 1.11-1.19x as long at 1024^2 and 0.90-1.15x
// at 4096^2 (24 December). The back substitution, doubles only, runs the rows walked upwards
// backwards (along_row).
// With m = length - 1 there are no rows below m: the plain Thomas order. cw holds the
// eliminated coefficient c[k*nw + w] of each row (towards row m) and, after them, the two
// ends' e/pivot of each line (nw values each); the eliminated right-hand side is kept in
// p_out. Edge: the group is the sweep's first or last line alone.
template <bool Edge, class T>
struct AdjacentLines {
  const AdiSweepT<T>& s;
  index_t l0, nw;
  T* cw;
  std::ptrdiff_t es = s.elem_stride;
  std::ptrdiff_t wofs = s.node_k ? 0 : es, sofs = s.node_k ? 0 : 1;
  T nk = s.node_k ? T(1) : T(0);
  AcrossMask<T> mask =
      Edge ? across_mask(s, l0, 1) : AcrossMask<T>{s.theta, T(1), T(1), 1, 1};

  std::ptrdiff_t row(index_t k) const { return static_cast<std::ptrdiff_t>(l0) + k * es; }
  T* c(index_t k) const { return cw + static_cast<std::ptrdiff_t>(k) * nw; }
  T* gp(bool up) const { return cw + static_cast<std::ptrdiff_t>(nw) * (s.length + up); }
  template <bool First, bool Last>
  AdiEntries<T> entries(std::ptrdiff_t n, T held) const {
    return adi_entries<First, Last, Edge>(s, n, held, mask, 1, wofs, sofs, nk);
  }

  // One row of the elimination: row k from the row eliminated before it (k - 1 going down,
  // k + 1 going up). First: the line's first (going down) or last (going up) row.
  template <bool Up, bool First>
  void eliminate_row(index_t k) const {
    const std::ptrdiff_t bk = row(k);
    T* __restrict ck = c(k);
    T* __restrict d = s.p_out + bk;
    const T* __restrict dprev = First ? d : (Up ? d + es : d - es);  // (not read on First)
    T* __restrict g = gp(Up);
    auto step = [&](index_t w) __attribute__((always_inline)) {
      AdiEntries<T> a = entries<!Up && First, Up && First>(bk + w, d[w]);
      if constexpr (Up) a = {a.rh, a.aw, a.ae};
      adi_eliminate<First>(a, First ? T(0) : g[w], First ? T(0) : dprev[w], ck[w], g[w], d[w]);
    };
    along_row<false>(nw, step);
  }
  void eliminate(bool up, index_t mr) const { eliminate_towards(*this, up, mr, s.length); }
  // Row mr from the rows eliminated above and below it, its solution into p_out.
  void meet(index_t mr) const {
    const std::ptrdiff_t bk = row(mr);
    T* __restrict x = s.p_out + bk;
    if (mr == 0) {  // a line of one row
#pragma omp simd
      for (index_t w = 0; w < nw; ++w) {
        T c, g;
        adi_eliminate<true>(entries<true, true>(bk + w, x[w]), T(0), T(0), c, g, x[w]);
      }
      return;
    }
    const T* __restrict dt = x - es;
    const T* __restrict gt = gp(false);
    if (mr == s.length - 1) {  // the last row: the plain order's last elimination step
      T* __restrict ck = c(mr);
#pragma omp simd
      for (index_t w = 0; w < nw; ++w) {
        const AdiEntries<T> a = entries<false, true>(bk + w, x[w]);
        T g;
        adi_eliminate<false>(a, gt[w], dt[w], ck[w], g, x[w]);
      }
      return;
    }
    // -aw x[m-1] + (1 + aw + ae) x[m] - ae x[m+1] = rh with x[m -/+ 1] = d + c x[m] and
    // 1 - c = e/pivot of either neighbour: the pivot 1 + aw gt + ae gb >= 1, no cancellation.
    const T* __restrict db = x + es;
    const T* __restrict gb = gp(true);
#pragma omp simd
    for (index_t w = 0; w < nw; ++w) {
      const AdiEntries<T> a = entries<false, false>(bk + w, x[w]);
      const T inv = T(1) / (T(1) + a.aw * gt[w] + a.ae * gb[w]);
      x[w] = (a.rh + a.aw * dt[w] + a.ae * db[w]) * inv;
    }
  }
  // Back substitution outwards from row mr: x[k] = d[k] + c[k] x[k -/+ 1].
  void substitute(bool up, index_t mr) const { substitute_from(*this, up, mr, s.length); }
  template <bool Up>
  void substitute_row(index_t k) const {
    const T* __restrict ck = c(k);
    T* __restrict x = s.p_out + row(k);
    const T* __restrict xn = x + (Up ? -es : es);
    along_row<!Up>(nw, [&](index_t w) __attribute__((always_inline)) {
      x[w] = x[w] + ck[w] * xn[w];
    });
  }
};

#if HF_SIMD4
// The elimination and back substitution of adi_rows_separate for a full group of W = 4 G
// double lines with unit element stride: G four-lane vectors (lane = line) as G independent
// recurrences, each 4 x 4 block of the lines' scratch rows transposed in registers (and the
// eliminated values transposed back into them). The lanes do adi_eliminate's arithmetic and
// the same back substitution: the same bits. cw: line w's rh, ae, aw at cw + (3w + 0/1/2) L
// (L = adi_separate_pitch(len)); out: line w's element k at out[w * ls + k].
template <int W>
inline void adi_separate_solve_simd4(index_t len, double* __restrict cw, double* __restrict out,
                                     std::ptrdiff_t ls) {
  using simd4::d4;
  static_assert(W % 4 == 0, "whole vectors of lines");
  constexpr int G = W / 4;
  // S: from one line's scratch to the next
  const std::ptrdiff_t L = adi_separate_pitch(len), S = 3 * L;
  d4 gp[G], dp[G];
  auto eliminate = [&](int g, bool first, d4 rh, d4 ae, d4 aw, d4& c, d4& d) {
    const d4 e = first ? d4{} + 1.0 : 1.0 + aw * gp[g];
    const d4 r = first ? rh : rh + aw * dp[g];
    const d4 inv = 1.0 / (e + ae);
    c = ae * inv;
    gp[g] = e * inv;
    d = r * inv;
    dp[g] = d;
  };
  auto rows = [&](const double* a, int g, index_t k, d4 (&v)[4]) {
    simd4::load_transposed(a + 4 * g * S + k, S, v);
  };
  auto put = [&](double* a, std::ptrdiff_t stride, int g, index_t k, d4 (&v)[4]) {
    simd4::store_transposed(a + 4 * g * stride + k, stride, v);
  };
  const index_t nb = len / 4 * 4;  // rows 0 .. nb-1 in 4 x 4 blocks, the rest by lanes
  for (index_t k0 = 0; k0 < nb; k0 += 4) {
    d4 rh[G][4], ae[G][4], aw[G][4], c[G][4], d[G][4];
    for (int g = 0; g < G; ++g) {
      rows(cw, g, k0, rh[g]);
      rows(cw + L, g, k0, ae[g]);
      rows(cw + 2 * L, g, k0, aw[g]);
    }
    for (int i = 0; i < 4; ++i)
      for (int g = 0; g < G; ++g)
        eliminate(g, k0 + i == 0, rh[g][i], ae[g][i], aw[g][i], c[g][i], d[g][i]);
    for (int g = 0; g < G; ++g) {
      put(cw + L, S, g, k0, c[g]);
      put(cw, S, g, k0, d[g]);
    }
  }
  for (index_t k = nb; k < len; ++k)
    for (int g = 0; g < G; ++g) {
      double* o = cw + 4 * g * S + k;
      d4 c, d;
      eliminate(g, k == 0, simd4::gather(o, S), simd4::gather(o + L, S),
                simd4::gather(o + 2 * L, S), c, d);
      simd4::scatter(o + L, S, c);
      simd4::scatter(o, S, d);
    }
  // Back substitution, x_k = d_k + c_k x_(k+1), from the last row (x = d) down.
  const index_t last = len - 1;
  d4 xn[G];
  for (int g = 0; g < G; ++g) xn[g] = dp[g];
  for (index_t k = last; k >= nb; --k)
    for (int g = 0; g < G; ++g) {
      const double* o = cw + 4 * g * S + k;
      if (k < last) xn[g] = simd4::gather(o, S) + simd4::gather(o + L, S) * xn[g];
      simd4::scatter(out + 4 * g * ls + k, ls, xn[g]);
    }
  for (index_t k0 = nb - 4; k0 >= 0; k0 -= 4)
    for (int g = 0; g < G; ++g) {
      d4 d[4], c[4], x[4];
      rows(cw, g, k0, d);
      rows(cw + L, g, k0, c);
      for (int i = 3; i >= 0; --i) {
        if (k0 + i < last) xn[g] = d[i] + c[i] * xn[g];
        x[i] = xn[g];
      }
      put(out, ls, g, k0, x);
    }
}
#endif

#if HF_SIMD4
// The interior entries (rows k0 .. k1-1, neither end of the line) of a separate double line
// with unit element stride, a vector of D's lanes (consecutive rows) at a time: adi_entries'
// arithmetic in its order, lane by lane (the same bits; tested), its fixed codes turned into a
// lane mask. GCC's own vectorisation of that loop gathered the held values, spilled and
// shuffled masks. Returns the first row not done (fewer than D's lanes remain).
template <class D, bool Edge>
inline index_t adi_entries_simd(const AdiSweepT<double>& s, std::ptrdiff_t base, index_t k0,
                                index_t k1, const AcrossMask<double>& m, std::ptrdiff_t ls,
                                std::ptrdiff_t wofs, std::ptrdiff_t sofs, double nk,
                                double* __restrict rh, double* __restrict ae,
                                double* __restrict aw) {
  using simd4::load;
  using simd4::store;
  constexpr int V = simd4::lanes<D>;
  const double* __restrict pin = s.p_in;
  const double* __restrict tc = s.t_across;
  const double* __restrict ta = s.t_along;
  const double* __restrict held = s.p_out;
  const double rest = 1.0 - nk;
  index_t k = k0;
  for (; k + V <= k1; k += V) {
    const std::ptrdiff_t n = base + k;
    const D p = load<D>(pin + n);
    D across;
    if constexpr (Edge) {
      const D tn = m.fn * load<D>(tc + n);
      const D ts = m.fs * (nk * load<D>(tc + n) + rest * load<D>(tc + n - m.os));
      across = tn * (load<D>(pin + n + m.on) - p) - ts * (p - load<D>(pin + n - m.os));
    } else {
      const D ts = load<D>(tc + n - sofs);
      across = load<D>(tc + n) * (load<D>(pin + n + ls) - p) - ts * (p - load<D>(pin + n - ls));
    }
    const D hr = s.h * load<D>(s.rc + n);
    const auto is_held = simd4::nonzero_bytes<D>(s.fixed + n);
    const D zero{};
    const D r = p + m.fac * hr * across + s.hs * load<D>(s.src + n);
    store(rh + k, is_held ? load<D>(held + n) : r);
    store(ae + k, is_held ? zero : hr * load<D>(ta + n));
    store(aw + k, is_held ? zero : hr * load<D>(ta + n - wofs));
  }
  return k;
}
#endif

// The entries of separate line `line` (rh, ae, aw at rh, rh + L, rh + 2 L; L =
// adi_separate_pitch(length)) in one pass along it: adi_entries, the interior rows in a
// vectorised loop, in `lanes`-wide explicit vectors (adi_entries_simd) where the line is of
// double with unit element stride and the target has them (1: the loop GCC vectorises).
template <int lanes, bool Edge, class T>
inline void adi_separate_entries(const AdiSweepT<T>& s, index_t line, T* rh) {
  const index_t len = s.length;
  const std::ptrdiff_t es = s.elem_stride, ls = s.line_stride;
  const std::ptrdiff_t wofs = s.node_k ? 0 : es, sofs = s.node_k ? 0 : ls;
  const T nk = s.node_k ? T(1) : T(0);
  const std::ptrdiff_t L = adi_separate_pitch(len);
  const AcrossMask<T> m =
      Edge ? across_mask(s, line, ls) : AcrossMask<T>{s.theta, T(1), T(1), ls, ls};
  const std::ptrdiff_t base = static_cast<std::ptrdiff_t>(line) * ls;
  T* __restrict ae = rh + L;
  T* __restrict aw = ae + L;
  const T* __restrict held = s.p_out;
  auto one = [&](index_t k, auto first_tag, auto last_tag) {
    constexpr bool first = decltype(first_tag)::value, last = decltype(last_tag)::value;
    const std::ptrdiff_t n = base + k * es;
    const AdiEntries<T> a = adi_entries<first, last, Edge>(s, n, held[n], m, ls, wofs, sofs, nk);
    rh[k] = a.rh; ae[k] = a.ae; aw[k] = a.aw;
  };
  using yes = std::true_type;
  using no = std::false_type;
  if (len == 1) {
    one(0, yes{}, yes{});
    return;
  }
  one(0, yes{}, no{});
  index_t k = 1;
#if HF_SIMD4
  if constexpr (std::is_same_v<T, double> && lanes > 1) {
    if (es == 1)
      k = adi_entries_simd<simd4::dvec<lanes>, Edge>(s, base, 1, len - 1, m, ls, wofs, sofs, nk,
                                                     rh, ae, aw);
  }
#endif
#pragma omp simd
  for (index_t kk = k; kk < len - 1; ++kk) one(kk, no{}, no{});
  one(len - 1, no{}, yes{});
}

// Separate lines (the x sweep): lines l0 .. l0+nw-1 (nw <= W). First each line's entries in one
// vectorised pass along the line into scratch (adi_separate_entries; rh, ae, aw: cw + (3w +
// 0/1/2) * L, L = adi_separate_pitch(len)), then the W recurrences in lockstep (independent
// chains hide the division's latency; for double lines with W a multiple of 4, four-lane
// vectors over 4 x 4 blocks of the scratch transposed in registers, adi_separate_solve_simd4:
// forced `omp simd` vectors over lines this far apart would need gathers), overwriting ae with
// the eliminated upper diagonal and rh with the eliminated rhs, then the solution. Edge: the
// group holds the sweep's first or last line.
template <int W, bool Edge, class T>
inline void adi_rows_separate(const AdiSweepT<T>& s, index_t l0, index_t nw, T* cw) {
  const index_t len = s.length;
  const std::ptrdiff_t es = s.elem_stride, ls = s.line_stride;
  const std::ptrdiff_t L = adi_separate_pitch(len);
  for (index_t w = 0; w < nw; ++w)
    adi_separate_entries<simd4::widest_lanes, Edge>(s, l0 + w, cw + 3 * w * L);
#if HF_SIMD4
  if constexpr (std::is_same_v<T, double> && W % 4 == 0) {
    if (nw == W && es == 1) {
      adi_separate_solve_simd4<W>(len, cw, s.p_out + static_cast<std::ptrdiff_t>(l0) * ls, ls);
      return;
    }
  }
#endif
  // Elimination, the W lines in lockstep.
  T gp[W];
  for (index_t w = 0; w < nw; ++w) {
    T* __restrict rh = cw + 3 * w * L;
    T* __restrict ae = rh + L;
    adi_eliminate<true>(AdiEntries<T>{rh[0], ae[0], T(0)}, T(0), T(0), ae[0], gp[w], rh[0]);
  }
  for (index_t k = 1; k < len; ++k) {
    for (index_t w = 0; w < nw; ++w) {
      T* __restrict rh = cw + 3 * w * L;
      T* __restrict ae = rh + L;
      const T* __restrict aw = ae + L;
      adi_eliminate<false>(AdiEntries<T>{rh[k], ae[k], aw[k]}, gp[w], rh[k - 1], ae[k], gp[w],
                           rh[k]);
    }
  }
  // Back substitution; each solution value is stored once.
  T* __restrict out = s.p_out;
  for (index_t w = 0; w < nw; ++w)
    out[static_cast<std::ptrdiff_t>(l0 + w) * ls + (len - 1) * es] = cw[3 * w * L + len - 1];
  for (index_t k = len - 2; k >= 0; --k) {
    for (index_t w = 0; w < nw; ++w) {
      T* __restrict d = cw + 3 * w * L;
      const T* __restrict c = d + L;
      const T x = d[k] + c[k] * d[k + 1];
      d[k] = x;
      out[static_cast<std::ptrdiff_t>(l0 + w) * ls + k * es] = x;
    }
  }
}

// Work item q's part of the scratch of the separate-line sweep s (3 W pitches).
template <int W, class T>
inline T* separate_scratch(const AdiSweepT<T>& s, T* scratch, index_t q) {
  return scratch + static_cast<std::ptrdiff_t>(q) * 3 * W * adi_separate_pitch(s.length);
}
// The group of separate lines from l0 (W of them, fewer at the end of the sweep); the
// sweep's first and last groups mask their missing neighbour lines.
template <int W, class T>
inline void adi_separate_group(const AdiSweepT<T>& s, index_t l0, T* cw) {
  const index_t nw = std::min<index_t>(W, s.count - l0);
  if (l0 == 0 || l0 + nw == s.count) adi_rows_separate<W, true>(s, l0, nw, cw);
  else adi_rows_separate<W, false>(s, l0, nw, cw);
}

// f(edge_tag, l, nw, cw) for the groups of the adjacent lines a .. b-1 (their scratch from
// scratch + a * per_line): the sweep's first and last lines each alone (Edge: masked
// neighbours), the others together.
template <class T, class F>
inline void for_adjacent_groups(const AdiSweepT<T>& s, index_t a, index_t b, T* scratch, F&& f) {
  const std::ptrdiff_t per_line = static_cast<std::ptrdiff_t>(s.length) + 2;
  T* cw = scratch + a * per_line;
  if (a < b && a == 0) {
    f(std::true_type{}, index_t(0), index_t(1), cw);
    cw += per_line;
    ++a;
  }
  const bool last = a < b && b == s.count;
  if (last) --b;
  if (a < b) {
    f(std::false_type{}, a, b - a, cw);
    cw += (b - a) * per_line;
  }
  if (last) f(std::true_type{}, b, index_t(1), cw);
}

}  // namespace detail

// The fused half step: the coefficients of each row are formed on the fly. Separate lines
// (the x sweep) are eliminated W at a time in lockstep, adjacent lines (the y sweep) all of
// a work item's lines together, row by row. The lines are dealt in contiguous runs to
// `slots` work items, each with its own part of `scratch` (adi_scratch_size<W>(s, slots)
// values). Adjacent lines: at most one run per thread, since wider rows stream better; where
// the lines meet at their middle row (tridiag_meet_row) each run is two work items, the rows
// above and below it, so that two threads each stream whole rows (detail::adjacent_phases).
// Bit-identical for any space, thread count and slot count.
template <int W, class Space, class T>
void adi_half_step(Space space, AdiSweepT<T> s, T* scratch, index_t slots) {
  static_assert(W >= 1);
  if (s.count <= 0 || s.length <= 0) return;
  [[maybe_unused]] bool big = true;  // Threads: parallel from space.min_parallel nodes on
  if constexpr (std::is_same_v<Space, Threads>)
    big = static_cast<long long>(s.count) * s.length >= space.min_parallel;
  if (s.line_stride == 1) {
    detail::adjacent_phases(space, s.count, s.length, slots, big,
                            [=](index_t a, index_t b, auto&& f) {
                              detail::for_adjacent_groups(
                                  s, a, b, scratch, [&](auto edge, index_t l, index_t nw, T* cw) {
                                    f(detail::AdjacentLines<decltype(edge)::value, T>{s, l, nw,
                                                                                      cw});
                                  });
                            });
    return;
  }
  const index_t groups = (s.count + W - 1) / W;  // lines are dealt in whole groups of W
  slots = std::max<index_t>(1, std::min(slots, groups));
  if constexpr (std::is_same_v<Space, Threads>) space.min_parallel = big ? 0 : slots + 1;
  parallel_for(space, slots, [=](index_t q) {
    const index_t g0 = part_begin(groups, slots, q), g1 = part_begin(groups, slots, q + 1);
    T* cw = detail::separate_scratch<W>(s, scratch, q);
    for (index_t g = g0; g < g1; ++g) detail::adi_separate_group<W>(s, g * W, cw);
  });
}

// pressure_coefficients and then the x half step `s` (adi_sweep_x over c), in one pass over
// the rows: each group of W rows has its coefficients formed just before it is swept, so the
// sweep reads them from cache instead of memory (the y half step then reads all of them).
// A group's sweep also needs the south face of the row below it: in a work item's first
// group that row is the previous item's last, so a first launch forms each item's last row.
// Each row's coefficients are formed once, by coeff_node as in pressure_coefficients: the
// same bits as the two separate passes, on any space, thread count and slot count.
template <int W, class Space, class T>
void adi_coefficients_and_x_half_step(Space space, GridViewT<T> g, PressureCoeffParams<T> p,
                                      const T* injection, PressureCoeffViewT<T> c,
                                      AdiSweepT<T> s, T* scratch, index_t slots) {
  static_assert(W >= 1);
  if (s.count <= 0 || s.length <= 0) return;
  const index_t groups = (s.count + W - 1) / W;
  slots = std::max<index_t>(1, std::min(slots, groups));
  if constexpr (std::is_same_v<Space, Threads>)
    space.min_parallel =
        static_cast<long long>(s.count) * s.length >= space.min_parallel ? 0 : slots + 1;
  const detail::CoeffConsts<T> k = detail::coeff_consts(g, p, injection);
  detail::with_coeff_flags(k, [&](auto nk, auto vel, auto inj) {
    constexpr bool NodeK = decltype(nk)::value, Vel = decltype(vel)::value,
                   Inj = decltype(inj)::value;
    // Rows l0 .. l1 - 1 of work item q.
    auto rows = [=](index_t q, index_t& l0, index_t& l1) {
      l0 = part_begin(groups, slots, q) * W;
      l1 = std::min(s.count, part_begin(groups, slots, q + 1) * W);
    };
    parallel_for(space, slots, [=](index_t q) {
      index_t l0, l1;
      rows(q, l0, l1);
      if (l0 < l1) detail::coefficient_row<NodeK, Vel, Inj>(g, k, injection, c, l1 - 1);
    });
    parallel_for(space, slots, [=](index_t q) {
      index_t a, b;
      rows(q, a, b);
      T* cw = detail::separate_scratch<W>(s, scratch, q);
      for (index_t l0 = a; l0 < b; l0 += W) {
        for (index_t j = l0; j < std::min(l0 + W, b - 1); ++j)
          detail::coefficient_row<NodeK, Vel, Inj>(g, k, injection, c, j);
        detail::adi_separate_group<W>(s, l0, cw);
      }
    });
  });
}

// Writes the held values into `out` at the listed held nodes (codes from `fixed`).
template <class T>
inline void set_held_values(const index_t* nodes, index_t n, const std::uint8_t* fixed,
                            FixedValues<T> values, T* out) {
  for (index_t q = 0; q < n; ++q) out[nodes[q]] = values.v[fixed[nodes[q]]];
}

// Sweep descriptions on a row-major nx * ny grid: x = implicit along rows, y = along columns.
template <class T>
AdiSweepT<T> adi_sweep_x(PressureCoeffViewT<T> c, const T* p_in, T* p_out) {
  AdiSweepT<T> s;
  s.p_in = p_in; s.p_out = p_out; s.t_along = c.t_x; s.t_across = c.t_y;
  s.rc = c.rc; s.src = c.src; s.fixed = c.fixed; s.node_k = c.node_k;
  s.count = c.ny; s.length = c.nx; s.line_stride = c.nx; s.elem_stride = 1;
  return s;
}
template <class T>
AdiSweepT<T> adi_sweep_y(PressureCoeffViewT<T> c, const T* p_in, T* p_out) {
  AdiSweepT<T> s;
  s.p_in = p_in; s.p_out = p_out; s.t_along = c.t_y; s.t_across = c.t_x;
  s.rc = c.rc; s.src = c.src; s.fixed = c.fixed; s.node_k = c.node_k;
  s.count = c.nx; s.length = c.ny; s.line_stride = 1; s.elem_stride = c.nx;
  return s;
}

}  // namespace hf
