// A float copy of a lattice's state, viewed as the kernels' T = float (the product runs
// double; the benchmarks and tests measure the float instantiation against it). The
// positions, radii, external forces, rest lengths and stiffnesses are rounded to float; the
// flags, bond ends and broken flags are the lattice's own (not copied), so the lattice must
// outlive the copy. Forces start at zero.
#pragma once
#include <vector>

#include "hydrofrac/core/lattice_builder.hpp"

namespace hf {

struct FloatLattice {
  std::vector<float> x, y, radius, fext_x, fext_y, fx, fy, rest, k;
  ParticleViewT<float> p;
  BondViewT<float> b;

  explicit FloatLattice(Lattice& L) {
    ParticleStore& ps = L.particles;
    BondStore& bs = L.bonds;
    auto copy = [](const std::vector<real>& v) { return std::vector<float>(v.begin(), v.end()); };
    x = copy(ps.x), y = copy(ps.y), radius = copy(ps.radius);
    fext_x = copy(ps.fext_x), fext_y = copy(ps.fext_y);
    fx.assign(ps.x.size(), 0.f), fy.assign(ps.x.size(), 0.f);
    rest = copy(bs.rest), k = copy(bs.k);
    p.x = x.data(), p.y = y.data(), p.radius = radius.data();
    p.fext_x = fext_x.data(), p.fext_y = fext_y.data(), p.fx = fx.data(), p.fy = fy.data();
    p.flags = ps.flags.data(), p.n = ps.size();
    b = {bs.i.data(), bs.j.data(), rest.data(), k.data(), bs.strength.data(), bs.broken.data(),
         bs.size()};
  }
  FloatLattice(const FloatLattice&) = delete;  // the views point into this object
  FloatLattice& operator=(const FloatLattice&) = delete;
};

}  // namespace hf
