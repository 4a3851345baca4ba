#include "hydrofrac/core/grid_coupling.hpp"

#include <stdexcept>
#include <string>

namespace hf {

GridCoupling::GridCoupling(index_t n_particles, const PressureGrid& grid,
                           DepositParams<real> params)
    : params_(params) {
  if (!(params.area_factor > 0 && params.area_factor <= 1))
    throw std::invalid_argument("coupling: area_factor must be in (0, 1], got " +
                                std::to_string(params.area_factor));
  if (!(params.grain_diameter > 0))
    throw std::invalid_argument("coupling: grain_diameter must be positive");
  if (!(params.cutoff > 0 && params.cutoff < 1))
    throw std::invalid_argument("coupling: solid fraction cutoff must be in (0, 1)");
  if (!(params.min_porosity > 0 && params.min_porosity < 1))
    throw std::invalid_argument("coupling: min_porosity must be in (0, 1)");
  if (n_particles < 0) throw std::invalid_argument("coupling: negative particle count");
  const auto n = static_cast<std::size_t>(n_particles);
  by_row_.assign(n, 0);
  gx_.assign(static_cast<std::size_t>(grid.size()), 0.0);
  gy_.assign(static_cast<std::size_t>(grid.size()), 0.0);
}

void GridCoupling::set_permeability_factor(std::vector<real> factor) {
  if (!factor.empty() && factor.size() != gx_.size())
    throw std::invalid_argument("coupling: permeability factor needs one value per grid node");
  for (real f : factor)
    if (!(f > 0)) throw std::invalid_argument("coupling: permeability factors must be positive");
  perm_factor_.assign(factor.begin(), factor.end());
}

}  // namespace hf
