// Relaxation drivers of the spring lattice to static equilibrium (SPEC.md section 2) on a
// caller's own SoA particles and bond list: the original code's colour-ordered "sor" sweep and
// a Jacobi-preconditioned nonlinear conjugate-gradient method (relax_cg). Header-only, no
// allocation: the caller passes scratch of relax_scratch_size(n_particles, n_bonds) values.
// core's Mechanics is a thin owner over these drivers (same bits).
//
// Units SI per unit thickness: positions and radii [m], stiffness k [N/m], forces [N/m],
// > 0 along +x / +y. Spring tension > 0 (eq. 15: f = k (|x_j - x_i| - L0)); broken bonds only
// repel (when shorter than L0). Walls (eq. 3) push inward. Particles with particle_fixed in
// p.flags (flags may be null) never move. Body force g and p.fext_x/y (nullable) act on
// every particle. On return p.fx, p.fy hold the net force at the final positions.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "hydrofrac/exec/parallel.hpp"
#include "hydrofrac/kernels/array_stagger.hpp"
#include "hydrofrac/kernels/lattice_forces.hpp"
#include "hydrofrac/kernels/lattice_stencil.hpp"
#include "hydrofrac/kernels/relax_kernels.hpp"
#include "hydrofrac/kernels/views.hpp"

namespace hf {

// Stopping rules and step controls (defaults as core's MechanicsParams).
template <class T>
struct RelaxParamsT {
  T tolerance = T(1e-8);        // converged: max |F| / force_scale over free particles <= this
  index_t max_iterations = 200000;  // sweeps (sor) or iterations (cg)
  T force_scale = T(1);         // k a [N/m]: the force the residual is measured in
  T box_width = T(1);           // [m]: last_displacement is reported as a fraction of it
  T displacement_tolerance = T(1e-7);  // the original criterion (reported, never stops)
  // sor only:
  T omega = T(1.1);             // over-relaxation, (0, 2)
  T step_cap = T(0.1);          // largest move per particle step, fraction of its radius
  index_t check_interval = 10;  // true residual every this many sweeps
  // cg only:
  T line_cap = T(0);            // largest particle move of a line step [m] (e.g. a/2); > 0
  T kmin = T(0);                // floor of the Jacobi diagonal [N/m] (e.g. 1e-12 k)
};
using RelaxParams = RelaxParamsT<real>;

template <class T>
struct RelaxResultT {
  bool converged = false;
  index_t iterations = 0;          // sweeps (sor) / CG iterations
  index_t force_evaluations = 0;   // full force passes (a sor sweep counts as one)
  T residual = T(0);               // final max |F| / force_scale over free particles
  T initial_residual = T(0);
  T last_displacement = T(0);      // largest move of the last sweep/step / box_width
  index_t displacement_criterion_iteration = -1;  // first iteration below
                                                  // displacement_tolerance (-1: never)
};
using RelaxResult = RelaxResultT<real>;

// Caller-owned scratch: 4 particle-sized arrays (CG vectors), one bond-sized array (the
// per-bond tension / length of the two-pass force evaluation) and the spring part of cg's
// Jacobi diagonal (particle-sized; null: cg walks every particle's bonds each iteration).
template <class T>
struct RelaxScratchT {
  T* zx = nullptr; T* zy = nullptr; T* dx = nullptr; T* dy = nullptr;  // n_particles each
  T* bond_scale = nullptr;                                               // n_bonds
  T* spring_diag = nullptr;                                              // n_particles
};
using RelaxScratch = RelaxScratchT<real>;

// Values of scratch relax_cg / relax_sor need (the particle-sized arrays staggered,
// array_stagger.hpp).
constexpr std::ptrdiff_t relax_scratch_size(index_t n_particles, index_t n_bonds) {
  return std::ptrdiff_t(5) * staggered_stride(n_particles) + std::ptrdiff_t(n_bonds);
}
// Carves one block of relax_scratch_size(n_particles, n_bonds) values into the arrays.
template <class T>
constexpr RelaxScratchT<T> relax_scratch(T* block, index_t n_particles, index_t n_bonds) {
  (void)n_bonds;
  const std::ptrdiff_t n = staggered_stride(n_particles);
  return {block, block + n, block + 2 * n, block + 3 * n, block + 5 * n, block + 4 * n};
}

// A colouring of the bond graph for sor: members[first[c] .. first[c+1]) are the particles
// of colour c, in increasing order; no two particles of one colour share a bond (core:
// colour_bond_graph). block > 0 sweeps the colours as a wavefront over blocks of that many
// consecutive particle indices (see sor_sweep); it must be at least the bond graph's
// bandwidth max |i - j| (core: sor_block_size), 0 sweeps colour after colour.
struct ColouringView {
  const index_t* members = nullptr;
  const index_t* first = nullptr;  // colours + 1 offsets
  index_t colours = 0;
  index_t block = 0;
};

// The members of colour k in block blk of c (all of colour k when c.block is 0).
struct MemberRange {
  const index_t* first;
  index_t count;
};
inline MemberRange colour_block_members(ColouringView c, index_t n, index_t k, index_t blk) {
  const index_t* m0 = c.members + c.first[k];
  const index_t* m1 = c.members + c.first[k + 1];
  if (c.block > 0 && c.block < n) {
    const index_t* lo = std::lower_bound(m0, m1, blk * c.block);
    m1 = std::lower_bound(lo, m1, (blk + 1) * c.block);
    m0 = lo;
  }
  return {m0, static_cast<index_t>(m1 - m0)};
}

// Stage t of one front of a colour wavefront over blocks: colour k updates its members in
// block base + dir (t - k) for 0 <= t - k < nb; returns their largest move. `lanes`: as
// sor_colour_sweep.
template <int lanes, class Space, class T>
T sor_front_stage(Space sp, ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc, WallsT<T> w,
                  BodyForceT<T> g, ColouringView c, T omega, T step_cap, index_t base, index_t dir,
                  index_t nb, index_t t) {
  T maxd = 0;
  for (index_t k = 0; k < c.colours; ++k) {
    if (t - k < 0 || t - k >= nb) continue;
    const MemberRange m = colour_block_members(c, p.n, k, base + dir * (t - k));
    maxd = std::max(maxd, sor_colour_sweep<lanes>(sp, p, b, inc, w, g, m.first, m.count, omega,
                                                   step_cap));
  }
  return maxd;
}

// One sor sweep over all colour classes; returns the largest move [m]. With c.block > 0 it
// runs as a wavefront: at stage t colour k updates its members in block t - k. A particle
// of colour k in block j then sees its neighbours (all within blocks j-1 .. j+1 when no bond
// spans more than `block` indices) exactly as in the plain colour-by-colour order: colours
// before k already moved this sweep, colours after k not yet. So the result is the same bits
// as the plain order; only the working set shrinks to a few blocks, which stay in cache
// instead of streaming every array once per colour.
// On two or more threads (Threads) the wavefront runs as two fronts, one thread each: the
// first over blocks 0 .. h - 1 upwards, the second over blocks nb - 1 .. h downwards (the
// same argument holds for a front that runs downwards). Their stages are aligned so that the
// two blocks at the middle, h - 1 and h, take colour k at the same stage: the same colour,
// which shares no bond. Until then neither front reads a block the other writes, so the
// fronts run unsynchronised in one launch, and the last stages one launch each. The same bits
// again. `lanes`: as sor_colour_sweep; 0 (the default) takes them by the order: the
// wavefront (c.block > 0), whose blocks stay in cache, simd4::sor_front_lanes (eight where the
// target has AVX-512), colour after colour, which streams, simd4::sor_lanes (four).
template <int lanes = 0, class Space, class T>
T sor_sweep(Space sp, ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc, WallsT<T> w,
            BodyForceT<T> g, ColouringView c, T omega, T step_cap) {
  if constexpr (lanes == 0) {
    if (c.block > 0)
      return sor_sweep<simd4::sor_front_lanes>(sp, p, b, inc, w, g, c, omega, step_cap);
    return sor_sweep<simd4::sor_lanes>(sp, p, b, inc, w, g, c, omega, step_cap);
  } else {
    const index_t nblocks = c.block > 0 ? (p.n + c.block - 1) / c.block : 1;
    if constexpr (std::is_same_v<Space, Threads>) {
      if (nblocks >= 2 && !detail::single_thread().load(std::memory_order_relaxed) &&
          thread_count() >= 2) {
        // front 0: blocks 0 .. h - 1 up; front 1: blocks nb - 1 down to h. Front f's local stage
        // is the global stage minus off[f], so that the middle blocks take colour k at the
        // global stage mid - 1 + k.
        const index_t h = nblocks / 2, len[2] = {h, nblocks - h};
        const index_t mid = std::max(len[0], len[1]);
        const index_t off[2] = {mid - len[0], mid - len[1]};
        const index_t base[2] = {0, nblocks - 1}, dir[2] = {1, -1};
        T part[2] = {0, 0};
        T* const out = part;
        // Stages [s0, s1) of both fronts, one front per thread.
        auto stages = [=](index_t s0, index_t s1) {
          parallel_for(Threads{0}, 2, [=](index_t f) {
            T m = out[f];
            for (index_t s = s0; s < s1; ++s)
              m = std::max(m, sor_front_stage<lanes>(Serial{}, p, b, inc, w, g, c, omega,
                                                     step_cap, base[f], dir[f], len[f],
                                                     s - off[f]));
            out[f] = m;
          });
        };
        stages(0, mid - 1);
        for (index_t s = mid - 1; s < mid + c.colours - 1; ++s) stages(s, s + 1);
        return std::max(part[0], part[1]);
      }
    }
    T maxd = 0;
    for (index_t t = 0; t < nblocks + c.colours - 1; ++t)
      maxd = std::max(maxd, sor_front_stage<lanes>(sp, p, b, inc, w, g, c, omega, step_cap, 0, 1,
                                                   nblocks, t));
    return maxd;
  }
}

// Net force into p.fx, p.fy (two owner-computes passes: per bond, then the per-particle CSR
// gather, which also reduces max |F| and F . d; same bits on any thread count). On a perfect
// lattice (inc.lattice.nx > 0) one stencil pass computes the same bits without the bond
// scratch (lattice_stencil.hpp). Returns max |F| over free particles [N/m] and, with a
// direction d (else null), F . d.
template <class Space, class T>
MaxDot<T> net_forces_dot(Space s, ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc,
                         WallsT<T> w, BodyForceT<T> g, RelaxScratchT<T> scratch, const T* dx,
                         const T* dy) {
  if (inc.lattice.nx > 0) return stencil_forces_max_dot(s, p, b, inc, w, g, dx, dy);
  bond_forces(s, p, b, scratch.bond_scale);
  return gather_bond_forces_max_dot(s, p, b, inc, scratch.bond_scale, w, g, dx, dy);
}
template <class Space, class T>
T net_forces(Space s, ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc, WallsT<T> w,
             BodyForceT<T> g, RelaxScratchT<T> scratch) {
  return net_forces_dot(s, p, b, inc, w, g, scratch, static_cast<const T*>(nullptr),
                        static_cast<const T*>(nullptr)).max;
}

// Polak-Ribiere (PR+) nonlinear conjugate gradients on the true energy, Jacobi
// preconditioned, with a secant line search on phi'(alpha) = -F(x + alpha d) . d,
// safeguarded by bracketing where contacts make phi' kink. Non-convergence is reported.
template <class Space, class T>
RelaxResultT<T> relax_cg(Space sp, ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc,
                         WallsT<T> w, BodyForceT<T> g, const RelaxParamsT<T>& prm,
                         RelaxScratchT<T> scr) {
  RelaxResultT<T> r;
  T* zx = scr.zx;
  T* zy = scr.zy;
  T* dx = scr.dx;
  T* dy = scr.dy;
  // Forces at the current positions: max |F| / force_scale and F . d.
  auto forces = [&](const T* ddx, const T* ddy) {
    MaxDot<T> m = net_forces_dot(sp, p, b, inc, w, g, scr, ddx, ddy);
    m.max /= prm.force_scale;
    return m;
  };
  r.residual = r.initial_residual = forces(nullptr, nullptr).max;
  r.force_evaluations = 1;
  if (r.residual <= prm.tolerance) {
    r.converged = true;
    return r;
  }
  // The springs' share of the Jacobi diagonal is fixed during a relaxation: once here.
  if (scr.spring_diag) spring_diagonal(sp, b, inc, scr.spring_diag);
  T rz = precondition(sp, p, b, inc, w, prm.kmin, zx, zy, scr.spring_diag).new_z;
  MaxDot<T> dir = update_direction(sp, p, zx, zy, T(0), dx, dy);  // .dot = F . d
  T alpha_prev = T(1);
  for (index_t it = 1; it <= prm.max_iterations; ++it) {
    r.iterations = it;
    T phi0 = -dir.dot;
    if (!(phi0 < T(0))) {  // not a descent direction: restart along z
      dir = update_direction(sp, p, zx, zy, T(0), dx, dy);
      phi0 = -rz;
    }
    const T dmax = dir.max;
    if (dmax == T(0)) break;
    // On a quadratic energy the first secant is exact.
    const T amax = prm.line_cap / dmax;
    const T sigma = std::min(alpha_prev, amax);
    move_along(sp, p, dx, dy, sigma);
    const T phis = -forces(dx, dy).dot;
    ++r.force_evaluations;
    T lo_a = 0, lo_p = phi0, hi_a = 0, hi_p = 0;
    bool has_hi = false;
    if (phis > T(0)) {
      hi_a = sigma, hi_p = phis, has_hi = true;
    } else {
      lo_a = sigma, lo_p = phis;
    }
    T alpha = (phis - phi0) > T(0) ? -phi0 * sigma / (phis - phi0) : T(2) * sigma;
    alpha = std::min(alpha, amax);
    T at = sigma;  // where the particles are now
    for (int ls = 0;; ++ls) {
      move_along(sp, p, dx, dy, alpha - at);
      at = alpha;
      const MaxDot<T> fa = forces(dx, dy);
      r.residual = fa.max;
      ++r.force_evaluations;
      if (ls >= 8) break;
      const T pa = -fa.dot;
      if (std::fabs(pa) <= T(0.3) * std::fabs(phi0)) break;
      if (pa > T(0)) {
        hi_a = alpha, hi_p = pa, has_hi = true;
      } else {
        lo_a = alpha, lo_p = pa;
      }
      T next;
      if (has_hi) {
        next = lo_a - lo_p * (hi_a - lo_a) / (hi_p - lo_p);
      } else {
        if (alpha >= amax) break;  // capped step, still descending: take it
        next = std::min(T(4) * alpha, amax);
      }
      alpha = next;
    }
    alpha_prev = alpha;
    r.last_displacement = alpha * dmax / prm.box_width;
    if (r.displacement_criterion_iteration < 0 &&
        r.last_displacement < prm.displacement_tolerance)
      r.displacement_criterion_iteration = it;
    if (r.residual <= prm.tolerance) {
      r.converged = true;
      return r;
    }
    const PreconditionDots<T> pd = precondition(sp, p, b, inc, w, prm.kmin, zx, zy, scr.spring_diag);
    const T beta = std::max<T>(T(0), (pd.new_z - pd.old_z) / rz);
    rz = pd.new_z;
    dir = update_direction(sp, p, zx, zy, beta, dx, dy);
  }
  return r;
}

// The original scheme: Gauss-Seidel sweeps over the colour classes, each particle moving to
// omega times its local equilibrium (sor_colour_sweep), the true residual every
// check_interval sweeps. Needs scratch only for the residual evaluation (bond_scale).
template <class Space, class T>
RelaxResultT<T> relax_sor(Space sp, ParticleViewT<T> p, BondViewT<T> b, IncidenceView inc,
                          WallsT<T> w, BodyForceT<T> g, ColouringView colouring,
                          const RelaxParamsT<T>& prm, RelaxScratchT<T> scr) {
  RelaxResultT<T> r;
  auto forces = [&] { return net_forces(sp, p, b, inc, w, g, scr) / prm.force_scale; };
  r.residual = r.initial_residual = forces();
  r.force_evaluations = 1;
  if (r.residual <= prm.tolerance) {
    r.converged = true;
    return r;
  }
  for (index_t sweep = 1; sweep <= prm.max_iterations; ++sweep) {
    const T maxd = sor_sweep(sp, p, b, inc, w, g, colouring, prm.omega, prm.step_cap);
    ++r.force_evaluations;
    r.iterations = sweep;
    r.last_displacement = maxd / prm.box_width;
    if (r.displacement_criterion_iteration < 0 &&
        r.last_displacement < prm.displacement_tolerance)
      r.displacement_criterion_iteration = sweep;
    if (sweep % prm.check_interval == 0 || sweep == prm.max_iterations) {
      r.residual = forces();
      ++r.force_evaluations;
      if (r.residual <= prm.tolerance) {
        r.converged = true;
        return r;
      }
    }
  }
  return r;
}

// CSR incidence of a bond list (the layout IncidenceView describes), serial, into caller
// arrays: first[n_particles + 1], bond[2 * n_bonds]. Each particle's list is in increasing
// bond order (as core's BondStore::build_incidence). Returns false (arrays unspecified) if a
// bond end lies outside [0, n_particles).
inline bool build_incidence(index_t n_particles, const index_t* bi, const index_t* bj,
                            index_t n_bonds, index_t* first, index_t* bond) {
  for (index_t q = 0; q <= n_particles; ++q) first[q] = 0;
  for (index_t e = 0; e < n_bonds; ++e) {
    if (bi[e] < 0 || bi[e] >= n_particles || bj[e] < 0 || bj[e] >= n_particles) return false;
    ++first[bi[e] + 1];
    ++first[bj[e] + 1];
  }
  for (index_t q = 0; q < n_particles; ++q) first[q + 1] += first[q];
  // Fill by bumping first[q] (the start of q's list), then shift back.
  for (index_t e = 0; e < n_bonds; ++e) {
    bond[first[bi[e]]++] = e;
    bond[first[bj[e]]++] = e;
  }
  for (index_t q = n_particles; q > 0; --q) first[q] = first[q - 1];
  first[0] = 0;
  return true;
}

}  // namespace hf
