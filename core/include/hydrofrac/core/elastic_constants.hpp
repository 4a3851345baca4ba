// Elastic constants of the central-force triangular lattice, measured as in a laboratory
// test (SPEC.md sections 2 and 8). Exact values: E_2D = 2k/sqrt(3) [N/m per unit thickness,
// i.e. Pa for l = 1 m], nu_2D = 1/3, isotropic.
//
// Uniaxial test: a rectangular block cut from a lattice rotated by theta is squeezed
// between two frictionless elastic walls, its other sides are free. Nothing prescribes the
// lateral strain: it comes out of the relaxation. In the interior (the central half along
// each axis, away from the jagged wall contacts) the displacement gradient is fitted by
// least squares and the virial stress averaged: E = sigma_load / eps_load,
// nu = -eps_side / eps_load. Used by tests/physics and by `hydrofrac study` (group elastic).
#pragma once
#include <cstddef>
#include <vector>

#include "hydrofrac/core/bond_store.hpp"
#include "hydrofrac/core/lattice_orientation.hpp"
#include "hydrofrac/core/mechanics.hpp"
#include "hydrofrac/core/particle_store.hpp"

namespace hf {

// E_2D of a lattice of spring stiffness k [N/m]: 2k/sqrt(3) (eq. 1 inverted).
inline real lattice_young_modulus(real k) { return 2 * k / 1.7320508075688772; }
inline constexpr real lattice_poisson_ratio = 1.0 / 3.0;

struct LatticeBlock {
  ParticleStore p;
  BondStore b;  // incidence built
};

// Lattice of spacing a [m] and stiffness k [N/m] in the given orientation, rotated by theta
// [rad] about the origin, cut to |x| <= Lx/2, |y| <= Ly/2; particles with fewer than 3 bonds
// are pruned (repeatedly) so no floppy ends remain. Strengths are infinite.
LatticeBlock rotated_block(real theta, real Lx, real Ly, real a, real k,
                           LatticeOrientation orientation = LatticeOrientation::rows);

// Least-squares fit u = G X + t of the displacements u = (x - X, y - Y) over `sel`:
// the small strains exx = dux/dX, eyy = duy/dY, exy = (dux/dY + duy/dX) / 2.
struct StrainFit {
  real exx = 0, eyy = 0, exy = 0;
};
StrainFit fit_strain(const std::vector<real>& X, const std::vector<real>& Y,
                     const std::vector<real>& x, const std::vector<real>& y,
                     const std::vector<index_t>& sel);

struct UniaxialTest {
  real theta_deg = 0;     // lattice rotation [deg]
  LatticeOrientation orientation = LatticeOrientation::rows;  // the lattice before rotation
  bool along_y = false;   // walls normal to y (else normal to x)
  real k = 2.0;           // spring stiffness [N/m], spacing a = 1 m
  real strain = 1e-4;     // imposed wall strain (compression)
  RelaxScheme scheme = RelaxScheme::cg;
  real tolerance = 1e-13;         // max |F| / (k a)
  index_t max_iterations = 20000;
};

struct UniaxialResult {
  real E = 0, nu = 0;                         // measured E_2D [Pa], nu_2D
  real s_load = 0, s_side = 0, s_shear = 0;   // mean interior stresses [Pa], + extensional
  std::size_t interior = 0;                   // particles averaged
  RelaxReport relax;                          // cost and convergence of the relaxation
};

// The block is 48 a long along the load and 40 a across (St Venant: the interior is then
// in uniaxial stress; a wide, short block develops a lateral stress ~ 1 % in its centre).
UniaxialResult uniaxial_squeeze(const UniaxialTest& t);

}  // namespace hf
