// Vertex colouring of the bond graph for the parallel Gauss-Seidel (SOR) relaxation: no
// two particles of one colour share a bond (intact or broken), so a colour class can be
// updated in parallel and the sweep is still Gauss-Seidel and deterministic.
#pragma once
#include <vector>

#include "hydrofrac/core/bond_store.hpp"

namespace hf {

struct Colouring {
  index_t colours = 0;
  std::vector<index_t> colour;  // per particle
  std::vector<index_t> first;   // colours + 1 offsets into members
  std::vector<index_t> members; // particles of colour c: members[first[c] .. first[c+1]), increasing
  index_t bandwidth = 0;        // max |i - j| over the bonds (the sor wavefront's smallest block)
};

// Greedy DSatur colouring (smallest colour not used by a coloured neighbour, most
// saturated particle first); the triangular lattice gets 3 colours, any graph a valid
// colouring (checked by is_valid_colouring). Needs bonds.build_incidence().
Colouring colour_bond_graph(const BondStore& bonds, index_t n_particles);

// True if no bond joins two particles of the same colour and every particle has a colour.
bool is_valid_colouring(const Colouring& c, const BondStore& bonds);

}  // namespace hf
