// Batched tridiagonal solves by the Thomas algorithm (no pivoting: for diagonally dominant
// or M-matrix systems, as the ADI half steps of eq. 9 produce). A raw pointer-plus-stride
// per-line solver `thomas_lines<W>` (serial) and a typed parallel front end. Two orders,
// chosen by the layout, with the same arithmetic per line (so the same bits):
//   adjacent lines (line_stride == 1, e.g. the columns of a row-major grid): every line of
//     the batch is eliminated together, row by row; each row is a unit-stride vectorised
//     loop over the lines, so the arrays stream like a STREAM kernel (narrow lockstep groups
//     instead read a few cache lines per row at a large stride, at a third of the speed).
//     The eliminated right-hand side is kept in rhs, the eliminated upper diagonal in
//     scratch (one value per unknown). The parallel front end eliminates batches of
//     tridiag_twist_min_unknowns or more from both ends towards the lines' middle row
//     (tridiag_meet_row), so that two threads each stream whole rows, not half rows: other
//     bits than thomas_lines (the same on any thread count).
//   separate lines (e.g. the rows of a row-major grid): W lines advance in lockstep as W
//     independent recurrences (which hide the division's latency). For double lines of unit
//     element stride and W a multiple of 4, four lines are one vector (simd4.hpp), filled
//     from 4 x 4 blocks transposed in registers (forced `omp simd` vectors over far-apart
//     lines need gathers, measured 2x slower); otherwise scalar chains.
#pragma once
#include <algorithm>
#include <cstddef>
#include <type_traits>

#include "hydrofrac/exec/exec.hpp"
#include "hydrofrac/kernels/simd4.hpp"

namespace hf {

// The row where the elimination of a batch of `count` adjacent lines of `length` rows meets:
// from tridiag_twist_min_unknowns unknowns on their middle row, length / 2 (the lines are
// eliminated from both ends, a twisted factorisation), so that two threads can each stream
// whole rows, the rows above and below it; smaller batches length - 1, the plain Thomas order
// (from row 0 down to the last row). It depends on the sizes only: the same bits on any
// thread count.
inline constexpr long long tridiag_twist_min_unknowns = 4096;
constexpr index_t tridiag_meet_row(index_t count, index_t length) {
  return length >= 3 && static_cast<long long>(count) * length >= tridiag_twist_min_unknowns
             ? length / 2
             : std::max<index_t>(length - 1, 0);
}

namespace detail {

// One row of the forward elimination (both orders): the eliminated upper diagonal c and
// right-hand side d of a row from its lower, diagonal, upper and rhs entries and the row
// before's c and d (0 and 0 for the first row, which gives 1/diag exactly).
template <class T>
inline void thomas_eliminate(T l, T di, T up, T r, T cp, T dp, T& c, T& d) {
  const T inv = T(1) / (di - l * cp);
  c = up * inv;
  d = (r - l * dp) * inv;
}

// A hint to fetch the cache line at p (no effect where the compiler has no such builtin).
template <class T>
inline void prefetch(const T* p) {
#if defined(__GNUC__) || defined(__clang__)
  __builtin_prefetch(p);
#else
  (void)p;
#endif
}

// Separate lines' prefetch: at every 8th element k, element k + 64 of each of the nw lines'
// four arrays (while that is inside the line).
template <class T>
inline void prefetch_lines_ahead(index_t k, index_t length, index_t nw, std::ptrdiff_t ls,
                                 std::ptrdiff_t es, const T* lo, const T* di, const T* up,
                                 const T* r) {
  constexpr index_t ahead = 64;
  if ((k & 7) != 0 || k + ahead >= length) return;
  for (index_t w = 0; w < nw; ++w) {
    const std::ptrdiff_t o = w * ls + (k + ahead) * es;
    prefetch(lo + o);
    prefetch(di + o);
    prefetch(up + o);
    prefetch(r + o);
  }
}

// Separate lines: W in lockstep, each line's arrays prefetched 64 elements ahead (the
// hardware prefetcher does not keep up with 4W streams: measured 20 % faster at 4096^2).
// scratch: eliminated upper diagonal c[k*W + w], then
// eliminated rhs d[(length + k)*W + w] (kept out of the strided arrays, which are then read
// once and written once).
template <int W, bool UnitElem, bool Full, class T>
inline void thomas_group(index_t nw_, index_t length, std::ptrdiff_t ls, std::ptrdiff_t es_,
                         const T* __restrict lo, const T* __restrict di,
                         const T* __restrict up, T* __restrict r, T* __restrict scratch) {
  // Contiguous lines: a constant stride; a full group: a constant width (unrolled loops).
  const std::ptrdiff_t es = UnitElem ? 1 : es_;
  const index_t nw = Full ? W : nw_;
  T* __restrict dd = scratch + static_cast<std::ptrdiff_t>(length) * W;
  for (index_t w = 0; w < nw; ++w) {
    const std::ptrdiff_t o = w * ls;
    thomas_eliminate(T(0), di[o], up[o], r[o], T(0), T(0), scratch[w], dd[w]);
  }
  for (index_t k = 1; k < length; ++k) {
    const std::ptrdiff_t ok = k * es;
    prefetch_lines_ahead(k, length, nw, ls, es, lo, di, up, r);
    T* __restrict c = scratch + static_cast<std::ptrdiff_t>(k) * W;
    const T* __restrict cp = scratch + static_cast<std::ptrdiff_t>(k - 1) * W;
    T* __restrict d = dd + static_cast<std::ptrdiff_t>(k) * W;
    const T* __restrict dp = dd + static_cast<std::ptrdiff_t>(k - 1) * W;
    for (index_t w = 0; w < nw; ++w) {
      const std::ptrdiff_t o = w * ls + ok;
      thomas_eliminate(lo[o], di[o], up[o], r[o], cp[w], dp[w], c[w], d[w]);
    }
  }
  {
    const T* __restrict d = dd + static_cast<std::ptrdiff_t>(length - 1) * W;
    const std::ptrdiff_t ok = static_cast<std::ptrdiff_t>(length - 1) * es;
    for (index_t w = 0; w < nw; ++w) r[w * ls + ok] = d[w];
  }
  for (index_t k = length - 2; k >= 0; --k) {
    const std::ptrdiff_t ok = k * es;
    const T* __restrict c = scratch + static_cast<std::ptrdiff_t>(k) * W;
    T* __restrict d = dd + static_cast<std::ptrdiff_t>(k) * W;
    const T* __restrict dn = d + W;
    for (index_t w = 0; w < nw; ++w) {
      const T x = d[w] - c[w] * dn[w];
      d[w] = x;
      r[w * ls + ok] = x;
    }
  }
}

#if HF_SIMD4
// thomas_group for a full group of contiguous double lines, W = 4 G: G four-lane vectors
// (lane = line) advance as G independent recurrences. Each 4 x 4 block (four lines, four
// consecutive elements) is loaded row by row and transposed in registers, and the solution
// transposed back; the lanes do thomas_group's arithmetic, so the bits are the same. The
// scratch layout (c[k*W + w], d[(length + k)*W + w]) is thomas_group's.
template <int W>
inline void thomas_group_simd4(index_t length, std::ptrdiff_t ls, const double* __restrict lo,
                               const double* __restrict di, const double* __restrict up,
                               double* __restrict r, double* __restrict scratch) {
  using simd4::d4;
  static_assert(W % 4 == 0, "whole vectors of lines");
  constexpr int G = W / 4;
  double* __restrict cs = scratch;
  double* __restrict ds = scratch + static_cast<std::ptrdiff_t>(length) * W;
  d4 cp[G] = {}, dp[G] = {};
  auto eliminate = [&](int g, index_t k, d4 l, d4 dg, d4 u, d4 rr) {
    const d4 inv = 1.0 / (dg - l * cp[g]);
    cp[g] = u * inv;
    dp[g] = (rr - l * dp[g]) * inv;
    simd4::store(cs + k * W + 4 * g, cp[g]);
    simd4::store(ds + k * W + 4 * g, dp[g]);
  };
  auto block = [&](const double* a, int g, index_t k, d4 (&v)[4]) {
    simd4::load_transposed(a + 4 * g * ls + k, ls, v);
  };
  const index_t nb = length / 4 * 4;  // elements 0 .. nb-1 in 4 x 4 blocks, the rest by lanes
  for (index_t k0 = 0; k0 < nb; k0 += 4) {
    prefetch_lines_ahead(k0, length, W, ls, 1, lo, di, up, r);
    d4 l[G][4], dg[G][4], u[G][4], rr[G][4];
    for (int g = 0; g < G; ++g) {
      block(lo, g, k0, l[g]);
      block(di, g, k0, dg[g]);
      block(up, g, k0, u[g]);
      block(r, g, k0, rr[g]);
      if (k0 == 0) l[g][0] = d4{};  // the first row has no lower entry
    }
    for (int i = 0; i < 4; ++i)
      for (int g = 0; g < G; ++g) eliminate(g, k0 + i, l[g][i], dg[g][i], u[g][i], rr[g][i]);
  }
  for (index_t k = nb; k < length; ++k)
    for (int g = 0; g < G; ++g) {
      const std::ptrdiff_t o = 4 * g * ls + k;
      const d4 l = k == 0 ? d4{} : simd4::gather(lo + o, ls);
      eliminate(g, k, l, simd4::gather(di + o, ls), simd4::gather(up + o, ls),
                simd4::gather(r + o, ls));
    }
  // Back substitution, x_k = d_k - c_k x_(k+1), from the last row (x = d) down.
  const index_t last = length - 1;
  d4 xn[G];
  for (int g = 0; g < G; ++g) xn[g] = dp[g];
  auto solution = [&](int g, index_t k) {
    const std::ptrdiff_t o = k * W + 4 * g;
    if (k < last) xn[g] = simd4::load(ds + o) - simd4::load(cs + o) * xn[g];
    return xn[g];
  };
  for (index_t k = last; k >= nb; --k)
    for (int g = 0; g < G; ++g) simd4::scatter(r + 4 * g * ls + k, ls, solution(g, k));
  for (index_t k0 = nb - 4; k0 >= 0; k0 -= 4)
    for (int g = 0; g < G; ++g) {
      d4 x[4];
      for (int i = 3; i >= 0; --i) x[i] = solution(g, k0 + i);
      simd4::store_transposed(r + 4 * g * ls + k0, ls, x);
    }
}
#endif

// f(w) for w = 0 .. nw-1 (the lines of a row) in one vectorised loop, from the last line
// where Backwards: rows walked upwards are walked backwards too, so that the arrays stream
// downwards without a break (up the rows but forwards along each row, the streams broke at
// every row: Thomas y's upper half 0.80-0.82x as fast, 24 December). GCC 12 vectorises a
// backward loop only over one element type: the ADI y sweep's elimination, which also reads
// byte flags, walks forwards (pressure_adi.hpp).
template <bool Backwards, class F>
[[gnu::always_inline]] inline void along_row(index_t nw, F&& f) {
  if constexpr (Backwards) {
#pragma omp simd
    for (index_t w = nw - 1; w >= 0; --w) f(w);
  } else {
#pragma omp simd
    for (index_t w = 0; w < nw; ++w) f(w);
  }
}

// The rows of lines of `length` rows met at row mr, in the order of their elimination
// (g.eliminate_row<Up, First>(k); upward: the rows below mr, from the last row up) and of
// their back substitution (g.substitute_row<Up>(k), outwards from mr).
template <class Lines>
inline void eliminate_towards(const Lines& g, bool upward, index_t mr, index_t length) {
  if (upward) {
    if (mr >= length - 1) return;
    g.template eliminate_row<true, true>(length - 1);
    for (index_t k = length - 2; k > mr; --k) g.template eliminate_row<true, false>(k);
  } else if (mr > 0) {
    g.template eliminate_row<false, true>(0);
    for (index_t k = 1; k < mr; ++k) g.template eliminate_row<false, false>(k);
  }
}
template <class Lines>
inline void substitute_from(const Lines& g, bool upward, index_t mr, index_t length) {
  if (upward) {
    for (index_t k = mr + 1; k < length; ++k) g.template substitute_row<true>(k);
  } else {
    for (index_t k = mr - 1; k >= 0; --k) g.template substitute_row<false>(k);
  }
}

// Adjacent lines: `nw` lines (line w at element offset w), eliminated row by row towards
// the meet row mr (tridiag_meet_row): rows 0 .. mr-1 from row 0 down (up = false), rows
// length-1 .. mr+1 from the last row up (the roles of lower and upper swapped), then row mr
// from both eliminated neighbours, then the back substitution outwards from it. mr =
// length - 1 is the plain Thomas order. c holds nw * length values (c[k*nw + w], the
// eliminated coefficient towards row mr), the eliminated rhs stays in r. Rows walked upwards
// run along the row backwards (along_row).
template <class T>
struct TridiagRows {
  index_t nw, length;
  std::ptrdiff_t es;
  const T* lo;
  const T* di;
  const T* up;
  T* r;
  T* c;

  // Row k from the row eliminated before it (k - 1 going down, k + 1 going up); First: the
  // first row eliminated (its neighbour entry is ignored, as lower[0] and upper[length-1]).
  template <bool Up, bool First>
  void eliminate_row(index_t k) const {
    const std::ptrdiff_t ok = k * es, prev = Up ? es : -es;
    T* __restrict ck = c + static_cast<std::ptrdiff_t>(k) * nw;
    const T* __restrict cp = ck + (Up ? nw : -nw);
    const T* __restrict to_prev = (Up ? up : lo) + ok;
    const T* __restrict dk = di + ok;
    const T* __restrict to_next = (Up ? lo : up) + ok;
    T* __restrict rk = r + ok;
    const T* __restrict rp = rk + prev;
    auto step = [&](index_t w) __attribute__((always_inline)) {
      if constexpr (First)
        thomas_eliminate(T(0), dk[w], to_next[w], rk[w], T(0), T(0), ck[w], rk[w]);
      else
        thomas_eliminate(to_prev[w], dk[w], to_next[w], rk[w], cp[w], rp[w], ck[w], rk[w]);
    };
    along_row<Up>(nw, step);
  }
  void eliminate(bool upward, index_t mr) const { eliminate_towards(*this, upward, mr, length); }
  void meet(index_t mr) const {
    if (mr == 0) {
      eliminate_row<false, true>(0);  // a line of one row
      return;
    }
    if (mr == length - 1) {  // the last row: the plain order's last elimination step
      eliminate_row<false, false>(mr);
      return;
    }
    const std::ptrdiff_t ok = mr * es;
    const T* __restrict cm = c + static_cast<std::ptrdiff_t>(mr) * nw;
    const T* __restrict ca = cm - nw;
    const T* __restrict cb = cm + nw;
    const T* __restrict lk = lo + ok;
    const T* __restrict dk = di + ok;
    const T* __restrict uk = up + ok;
    T* __restrict x = r + ok;
    const T* __restrict da = x - es;
    const T* __restrict db = x + es;
#pragma omp simd
    for (index_t w = 0; w < nw; ++w) {
      const T inv = T(1) / (dk[w] - lk[w] * ca[w] - uk[w] * cb[w]);
      x[w] = (x[w] - lk[w] * da[w] - uk[w] * db[w]) * inv;
    }
  }
  // Back substitution outwards from row mr: x[k] = d[k] - c[k] x[k -/+ 1].
  void substitute(bool upward, index_t mr) const { substitute_from(*this, upward, mr, length); }
  template <bool Up>
  void substitute_row(index_t k) const {
    const T* __restrict ck = c + static_cast<std::ptrdiff_t>(k) * nw;
    T* __restrict x = r + k * es;
    const T* __restrict xn = x + (Up ? -es : es);
    along_row<!Up>(nw, [&](index_t w) __attribute__((always_inline)) {
      x[w] = x[w] - ck[w] * xn[w];
    });
  }
};

// The plain order on adjacent lines (TridiagRows met at the last row).
template <class T>
inline void thomas_rows(index_t nw, index_t length, std::ptrdiff_t es, const T* lo,
                        const T* di, const T* up, T* r, T* c) {
  const TridiagRows<T> g{nw, length, es, lo, di, up, r, c};
  g.eliminate(false, length - 1);
  g.meet(length - 1);
  g.substitute(false, length - 1);
}

// The three phases of a batch of `count` adjacent lines of `length` rows met at
// tridiag_meet_row, over `slots` work items at most one run of lines per thread, each run two
// work items where the lines meet at their middle row (the rows above and below it: two
// threads each stream whole rows). lines(a, b, f) calls f(g) for the line groups g
// (TridiagRows, AdjacentLines) of the lines a .. b-1; each phase calls g.eliminate(upward,
// mr), g.meet(mr) or g.substitute(upward, mr) on them. Three launches; Threads runs them in
// parallel where `parallel`.
template <class Space, class Lines>
void adjacent_phases(Space space, index_t count, index_t length, index_t slots, bool parallel,
                     Lines lines) {
  const index_t mr = tridiag_meet_row(count, length);
  const index_t halves = mr < length - 1 ? 2 : 1;
  const index_t runs =
      std::clamp<index_t>(std::min<index_t>(slots, std::max(1, thread_count())) / halves, 1,
                          count);
  const index_t items = runs * halves;
  if constexpr (std::is_same_v<Space, Threads>) space.min_parallel = parallel ? 0 : items + 1;
  auto each = [=](index_t r, auto&& f) {
    lines(part_begin(count, runs, r), part_begin(count, runs, r + 1), f);
  };
  parallel_for(space, items, [=](index_t q) {
    each(q / halves, [&](const auto& g) { g.eliminate(q % halves == 1, mr); });
  });
  parallel_for(space, runs, [=](index_t r) { each(r, [&](const auto& g) { g.meet(mr); }); });
  parallel_for(space, items, [=](index_t q) {
    each(q / halves, [&](const auto& g) { g.substitute(q % halves == 1, mr); });
  });
}

}  // namespace detail

// Scratch values thomas_lines<W> needs: one per unknown for adjacent lines
// (line_stride == 1), 2*W*length otherwise.
template <int W>
constexpr std::ptrdiff_t thomas_lines_scratch_size(index_t count, index_t length,
                                                   std::ptrdiff_t line_stride) {
  return line_stride == 1 ? static_cast<std::ptrdiff_t>(count) * length
                          : static_cast<std::ptrdiff_t>(2) * W * length;
}

// Solves `count` independent tridiagonal systems of `length` unknowns, serially. Element k
// of line l of each array is at [l*line_stride + k*elem_stride]:
//   lower[k] x[k-1] + diag[k] x[k] + upper[k] x[k+1] = rhs[k]   (lower[0], upper[length-1]
// are ignored). The solution overwrites rhs; `scratch` holds
// thomas_lines_scratch_size<W>(count, length, line_stride) values. Adjacent lines
// (line_stride == 1) are eliminated all together row by row; others W at a time in
// lockstep. Each line's arithmetic does not depend on W, count, the order or the other lines.
template <int W, class T>
inline void thomas_lines(index_t count, index_t length, std::ptrdiff_t line_stride,
                         std::ptrdiff_t elem_stride, const T* lower, const T* diag,
                         const T* upper, T* rhs, T* scratch) {
  static_assert(W >= 1, "lines per group must be positive");
  if (count <= 0 || length <= 0) return;
  if (line_stride == 1) {
    detail::thomas_rows(count, length, elem_stride, lower, diag, upper, rhs, scratch);
    return;
  }
  for (index_t l0 = 0; l0 < count; l0 += W) {
    const index_t nw = std::min<index_t>(W, count - l0);
    const std::ptrdiff_t base = static_cast<std::ptrdiff_t>(l0) * line_stride;
    const T* lo = lower + base;
    const T* di = diag + base;
    const T* up = upper + base;
    T* r = rhs + base;
#if HF_SIMD4
    if constexpr (std::is_same_v<T, double> && W % 4 == 0) {
      if (elem_stride == 1 && nw == W) {
        detail::thomas_group_simd4<W>(length, line_stride, lo, di, up, r, scratch);
        continue;
      }
    }
#endif
    if (elem_stride == 1 && nw == W)
      detail::thomas_group<W, true, true>(W, length, line_stride, 1, lo, di, up, r, scratch);
    else if (elem_stride == 1)
      detail::thomas_group<W, true, false>(nw, length, line_stride, 1, lo, di, up, r, scratch);
    else
      detail::thomas_group<W, false, false>(nw, length, line_stride, elem_stride, lo, di, up, r,
                                            scratch);
  }
}

// One tridiagonal system of `length` unknowns in contiguous arrays (scratch: 2*length values).
template <class T>
inline void thomas_solve(index_t length, const T* lower, const T* diag, const T* upper, T* rhs,
                         T* scratch) {
  thomas_lines<1>(1, length, 0, 1, lower, diag, upper, rhs, scratch);
}

// Typed front end: a batch of tridiagonal lines in four arrays of the same layout, element k
// of line l at [l * line_stride + k * elem_stride] (any units: the solve is linear; T float
// or double). Common layouts of a row-major nx * ny array a[j*nx + i]:
//   lines along x (rows):    count = ny, length = nx, line_stride = nx, elem_stride = 1
//   lines along y (columns): count = nx, length = ny, line_stride = 1,  elem_stride = nx
//   separate contiguous systems packed one after another: line_stride = length, elem_stride = 1
// W is the lockstep width for separate lines (4 on a CPU; 1 on a GPU, one line per work
// item); adjacent lines ignore it.
template <class T>
struct TridiagLinesView {
  const T* lower = nullptr;
  const T* diag = nullptr;
  const T* upper = nullptr;
  T* rhs = nullptr;  // in: right-hand sides; out: solutions
  index_t count = 0, length = 0;
  std::ptrdiff_t line_stride = 0, elem_stride = 0;
};

// Scratch values solve_tridiag_lines<W> needs for the batch `s` split into `slots` work
// items: one per unknown for adjacent lines, 2*W*length per item otherwise.
template <int W, class T>
constexpr std::ptrdiff_t thomas_scratch_size(const TridiagLinesView<T>& s, index_t slots) {
  return s.line_stride == 1 ? thomas_lines_scratch_size<W>(s.count, s.length, 1)
                            : thomas_lines_scratch_size<W>(s.count, s.length, s.line_stride) *
                                  std::max<index_t>(slots, 1);
}

// Solves every line of `s` in parallel: the lines are dealt in contiguous runs (whole groups
// of W; adjacent lines: at most one run per thread, since wider rows stream better, and met
// at tridiag_meet_row, detail::adjacent_phases) to `slots` work items, each with its own
// part of the scratch, which holds thomas_scratch_size<W>(s, slots) values. No pivoting: the
// systems must be diagonally dominant (or M-matrices). No allocation; no checks (a zero pivot
// gives inf/nan). The result is bit-identical for any space, thread count and slot count.
template <int W, class Space, class T>
void solve_tridiag_lines(Space space, TridiagLinesView<T> s, T* scratch, index_t slots) {
  if (s.count <= 0 || s.length <= 0) return;
  [[maybe_unused]] bool parallel = true;  // Threads: parallel from space.min_parallel unknowns
  if constexpr (std::is_same_v<Space, Threads>)
    parallel = static_cast<long long>(s.count) * s.length >= space.min_parallel;
  if (s.line_stride == 1) {
    detail::adjacent_phases(space, s.count, s.length, slots, parallel,
                            [=](index_t a, index_t b, auto&& f) {
                              f(detail::TridiagRows<T>{b - a, s.length, s.elem_stride,
                                                       s.lower + a, s.diag + a, s.upper + a,
                                                       s.rhs + a, scratch + a * s.length});
                            });
    return;
  }
  const index_t groups = (s.count + W - 1) / W;
  slots = std::max<index_t>(1, std::min(slots, groups));
  if constexpr (std::is_same_v<Space, Threads>) space.min_parallel = parallel ? 0 : slots + 1;
  parallel_for(space, slots, [=](index_t q) {
    const index_t g0 = part_begin(groups, slots, q), g1 = part_begin(groups, slots, q + 1);
    const index_t l0 = g0 * W, l1 = std::min(s.count, g1 * W);
    if (l1 <= l0) return;
    const std::ptrdiff_t off = static_cast<std::ptrdiff_t>(l0) * s.line_stride;
    thomas_lines<W>(l1 - l0, s.length, s.line_stride, s.elem_stride, s.lower + off,
                    s.diag + off, s.upper + off, s.rhs + off,
                    scratch + static_cast<std::ptrdiff_t>(q) * 2 * W * s.length);
  });
}

}  // namespace hf
