// Owner of the particle <-> grid coupling scratch (cell bins, pressure gradient) and the
// host-side entry points of the coupling kernels (kernels/coupling.hpp).
#pragma once
#include <algorithm>
#include <vector>

#include "hydrofrac/core/staggered_vector.hpp"
#include "hydrofrac/core/particle_store.hpp"
#include "hydrofrac/core/pressure_grid.hpp"
#include "hydrofrac/kernels/coupling.hpp"

namespace hf {

class GridCoupling {
 public:
  // Validates the parameters (factor in (0, 1], grain diameter > 0, cutoff in (0, 1)) and
  // sizes the scratch for this particle count and grid; throws std::invalid_argument.
  GridCoupling(index_t n_particles, const PressureGrid& grid, DepositParams<real> params);

  // Particles -> grid: bins the particles, then fills solid fraction, porosity,
  // permeability, number density and (when dt > 0) solid velocity. dt [s].
  template <class Space>
  void deposit(Space s, ParticleStore& p, PressureGrid& g, real dt);

  // Grid -> particles: seepage forces into p.fext_x, p.fext_y [N/m] from the current P.
  // Needs the number density of the last deposit().
  template <class Space>
  void seepage(Space s, ParticleStore& p, PressureGrid& g);

  const DepositParams<real>& params() const { return params_; }
  void set_permeability_factor(std::vector<real> factor);  // per node, or empty for none
  const staggered_vector<real>& grad_x() const { return gx_; }
  const staggered_vector<real>& grad_y() const { return gy_; }

 private:
  DepositParams<real> params_;
  std::vector<index_t> by_row_, row_counts_, deposit_offsets_;
  staggered_vector<real> gx_, gy_, perm_factor_;
  std::vector<real> deposit_values_;  // packed cell rows; grows when a row fills up
};

template <class Space>
void GridCoupling::deposit(Space s, ParticleStore& p, PressureGrid& g, real dt) {
  const index_t slots = std::max(1, thread_count());
  row_counts_.resize(static_cast<std::size_t>(bin_row_counts_size(g.ny(), slots)));
  const CellBinsView bins{by_row_.data(), row_counts_.data(), p.size(), g.ny() - 1, slots};
  bin_particles(s, p.view(), g.view(), bins);
  DepositParams<real> prm = params_;
  prm.dt = dt;
  prm.permeability_factor = perm_factor_.empty() ? nullptr : perm_factor_.data();
  const auto values = static_cast<std::size_t>(deposit_values_size(bins, slots));
  if (deposit_values_.size() < values) deposit_values_.resize(values + values / 8);
  deposit_offsets_.resize(static_cast<std::size_t>(deposit_offsets_size(g.nx(), slots)));
  deposit_particles(s, p.view(), g.view(), bins, prm,
                    DepositScratch<real>{deposit_values_.data(), deposit_offsets_.data()}, slots);
}

template <class Space>
void GridCoupling::seepage(Space s, ParticleStore& p, PressureGrid& g) {
  pressure_gradient(s, g.view(), gx_.data(), gy_.data());
  seepage_force(s, p.view(), g.view(), gx_.data(), gy_.data());
}

}  // namespace hf
