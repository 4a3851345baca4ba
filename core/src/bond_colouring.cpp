#include "hydrofrac/core/bond_colouring.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <stdexcept>
#include <tuple>

namespace hf {

Colouring colour_bond_graph(const BondStore& bonds, index_t n) {
  const IncidenceView inc = bonds.incidence();
  const BondView ends{.i = bonds.i.data(), .j = bonds.j.data(), .n = bonds.size()};
  if (inc.n != n)
    throw std::invalid_argument("colour_bond_graph: build the bond incidence for these particles first");
  Colouring c;
  c.colour.assign(static_cast<std::size_t>(n), -1);
  // DSatur: colour next the uncoloured particle with the most distinct neighbour colours
  // (ties: more neighbours, then lower index), with the smallest free colour. On the
  // triangular lattice every pick sees a coloured edge, so it finds the 3-colouring.
  std::vector<std::uint64_t> seen_mask(static_cast<std::size_t>(n), 0);  // colours < 64
  std::vector<index_t> sat(static_cast<std::size_t>(n), 0);
  std::set<std::tuple<index_t, index_t, index_t>> heap;  // (-sat, -degree, q)
  auto degree = [&](index_t q) { return inc.first[q + 1] - inc.first[q]; };
  for (index_t q = 0; q < n; ++q) heap.emplace(0, -degree(q), q);
  std::vector<char> used;
  while (!heap.empty()) {
    const index_t q = std::get<2>(*heap.begin());
    heap.erase(heap.begin());
    used.assign(used.size(), 0);
    for (index_t k = inc.first[q]; k < inc.first[q + 1]; ++k) {
      const index_t oc = c.colour[other_end(ends, inc.bond[k], q)];
      if (oc >= 0) {
        if (static_cast<std::size_t>(oc) >= used.size()) used.resize(oc + 1, 0);
        used[oc] = 1;
      }
    }
    index_t col = 0;
    while (static_cast<std::size_t>(col) < used.size() && used[col]) ++col;
    c.colour[q] = col;
    if (col + 1 > c.colours) c.colours = col + 1;
    for (index_t k = inc.first[q]; k < inc.first[q + 1]; ++k) {
      const index_t o = other_end(ends, inc.bond[k], q);
      if (c.colour[o] >= 0 || o == q) continue;
      const bool fresh = col >= 64 || !(seen_mask[o] & (std::uint64_t{1} << col));
      if (!fresh) continue;
      if (col < 64) seen_mask[o] |= std::uint64_t{1} << col;
      heap.erase({-sat[o], -degree(o), o});
      ++sat[o];
      heap.emplace(-sat[o], -degree(o), o);
    }
  }
  c.first.assign(static_cast<std::size_t>(c.colours) + 1, 0);
  for (index_t q = 0; q < n; ++q) ++c.first[c.colour[q] + 1];
  for (index_t k = 0; k < c.colours; ++k) c.first[k + 1] += c.first[k];
  c.members.assign(static_cast<std::size_t>(n), 0);
  std::vector<index_t> fill(c.first.begin(), c.first.end() - 1);
  for (index_t q = 0; q < n; ++q) c.members[fill[c.colour[q]]++] = q;
  for (index_t e = 0; e < bonds.size(); ++e)
    c.bandwidth = std::max(c.bandwidth, std::abs(bonds.i[e] - bonds.j[e]));
  return c;
}

bool is_valid_colouring(const Colouring& c, const BondStore& bonds) {
  for (const index_t col : c.colour)
    if (col < 0 || col >= c.colours) return false;
  for (index_t e = 0; e < bonds.size(); ++e)
    if (c.colour[bonds.i[e]] == c.colour[bonds.j[e]]) return false;
  return true;
}

}  // namespace hf
