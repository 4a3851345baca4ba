#include "hydrofrac/core/bond_store.hpp"

#include <stdexcept>
#include <utility>

#include "hydrofrac/kernels/lattice_stencil.hpp"

namespace hf {

index_t BondStore::add(index_t a, index_t b, real rest_length, real stiffness, real strength_) {
  if (a == b) throw std::invalid_argument("BondStore::add: a bond needs two distinct particles");
  if (a > b) std::swap(a, b);
  i.push_back(a);
  j.push_back(b);
  rest.push_back(rest_length);
  k.push_back(stiffness);
  strength.push_back(static_cast<float>(strength_));
  broken.push_back(0);
  return size() - 1;
}

void BondStore::build_incidence(index_t n_particles) {
  const auto n = static_cast<std::size_t>(n_particles);
  inc_first.assign(n + 1, 0);
  for (index_t e = 0; e < size(); ++e) {
    if (i[e] < 0 || j[e] >= n_particles)
      throw std::out_of_range("BondStore::build_incidence: bond end outside the particle range");
    ++inc_first[static_cast<std::size_t>(i[e]) + 1];
    ++inc_first[static_cast<std::size_t>(j[e]) + 1];
  }
  for (std::size_t p = 0; p < n; ++p) inc_first[p + 1] += inc_first[p];
  const auto m = static_cast<std::size_t>(inc_first[n]);
  inc_bond.assign(m, 0);
  std::vector<index_t> fill(inc_first.begin(), inc_first.end() - 1);
  for (index_t e = 0; e < size(); ++e) {  // increasing e: each list ends up sorted by bond
    inc_bond[fill[static_cast<std::size_t>(i[e])]++] = e;
    inc_bond[fill[static_cast<std::size_t>(j[e])]++] = e;
  }
  lattice = find_lattice_stencil(i.data(), j.data(), size(), n_particles);
}

BondView BondStore::view() {
  return {i.data(), j.data(), rest.data(), k.data(), strength.data(), broken.data(), size()};
}

IncidenceView BondStore::incidence() const {
  return {inc_first.data(), inc_bond.data(),
          inc_first.empty() ? 0 : static_cast<index_t>(inc_first.size() - 1), lattice};
}

}  // namespace hf
