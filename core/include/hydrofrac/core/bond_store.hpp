// Owner of the springs (bonds) and of each particle's bonds in CSR order.
#pragma once
#include <cstdint>
#include <vector>

#include "hydrofrac/kernels/views.hpp"

namespace hf {

class BondStore {
 public:
  index_t size() const { return static_cast<index_t>(i.size()); }

  // Appends a bond between particles a < b (swapped if needed); returns its index.
  index_t add(index_t a, index_t b, real rest_length, real stiffness, real strength);

  // Builds the per-particle incidence lists (CSR) for n_particles; bonds of each particle
  // are listed in increasing bond index. Call after the last add(). Also recognises a
  // perfect lattice (build_lattice's bonds, in its order): incidence().lattice describes it.
  void build_incidence(index_t n_particles);

  BondView view();
  IncidenceView incidence() const;

  std::vector<index_t> i, j;
  std::vector<real> rest, k;
  std::vector<float> strength;  // f_c [N/m] (float: see BondViewT)
  std::vector<std::uint8_t> broken;

  std::vector<index_t> inc_first, inc_bond;
  LatticeStencil lattice;  // nx = 0: the bonds are not a perfect lattice
};

}  // namespace hf
