// Relaxes this program's own small triangular spring lattice, held in its own SoA arrays,
// with hydrofrac's header-only CG driver: uniaxial compression between two elastic walls.
// Checks: the relaxation converges, the two walls carry the same force (equilibrium), and
// the measured Young's modulus matches eq. 1, E = 2k / sqrt(3), to within the free-edge
// effect of a small lattice.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include <hydrofrac/kernels/relax.hpp>

int main() {
  using hf::index_t;
  const index_t nx = 20, ny = 23;  // particles per row, rows
  const double a = 1.0, k = 1.0e3, h_row = a * std::sqrt(3.0) / 2;
  const index_t n = nx * ny;

  // Particles: (i, j) at x = i a + (j odd ? a/2 : 0), y = j h_row, radius a/2.
  std::vector<double> x(n), y(n), radius(n, a / 2), fx(n), fy(n);
  std::vector<std::uint8_t> flags(n, 0);
  for (index_t j = 0; j < ny; ++j)
    for (index_t i = 0; i < nx; ++i) {
      x[j * nx + i] = i * a + (j % 2 ? a / 2 : 0);
      y[j * nx + i] = j * h_row;
    }
  // Bonds to (i+1, j) and the two neighbours in row j+1.
  std::vector<index_t> bi, bj;
  auto bond = [&](index_t p, index_t q) { bi.push_back(p); bj.push_back(q); };
  for (index_t j = 0; j < ny; ++j)
    for (index_t i = 0; i < nx; ++i) {
      const index_t p = j * nx + i;
      if (i + 1 < nx) bond(p, p + 1);
      if (j + 1 == ny) continue;
      const index_t lo = j % 2 ? i : i - 1;  // first neighbour in the row above
      for (index_t c = lo; c <= lo + 1; ++c)
        if (c >= 0 && c < nx) bond(p, (j + 1) * nx + c);
    }
  const auto nb = static_cast<index_t>(bi.size());
  std::vector<double> rest(nb, a), stiff(nb, k);
  std::vector<float> strength(nb, 1e30f);  // tensile strengths (float, as hf::BondView takes)
  std::vector<std::uint8_t> broken(nb, 0);

  // CSR incidence (each particle's bonds, in a fixed order) into our own arrays.
  std::vector<index_t> first(n + 1), inc_bond(2 * nb);
  if (!hf::build_incidence(n, bi.data(), bj.data(), nb, first.data(), inc_bond.data())) return 2;

  hf::ParticleView p{};
  p.x = x.data(); p.y = y.data(); p.radius = radius.data();
  p.fx = fx.data(); p.fy = fy.data(); p.flags = flags.data(); p.n = n;
  hf::BondView b{bi.data(), bj.data(), rest.data(), stiff.data(), strength.data(),
                 broken.data(), nb};
  hf::IncidenceView inc{first.data(), inc_bond.data(), n};

  // Walls touching the bottom and top rows; the top wall pushes down by 0.1 % of the height.
  const double height = (ny - 1) * h_row, shift = 1e-3 * height;
  hf::Walls w;
  w.bottom = -a / 2;
  w.top = height + a / 2 - shift;
  w.left = -1e9; w.right = 1e9;   // unused
  w.k = 100 * k;
  w.active = hf::wall_bottom | hf::wall_top;

  hf::RelaxParams prm;
  prm.tolerance = 1e-10;          // max |F| / (k a)
  prm.force_scale = k * a;
  prm.box_width = nx * a;
  prm.line_cap = a / 2;
  prm.kmin = 1e-12 * k;
  prm.max_iterations = 20000;
  std::vector<double> scratch(hf::relax_scratch_size(n, nb));
  const hf::RelaxResult r = hf::relax_cg(hf::Threads{}, p, b, inc, w, hf::BodyForce{}, prm,
                                         hf::relax_scratch(scratch.data(), n, nb));

  // Wall forces [N/m] and the strain of the lattice between its bottom and top rows.
  double f_bottom = 0, f_top = 0, y_bottom = 0, y_top = 0;
  for (index_t q = 0; q < n; ++q) {
    double gx = 0, gy = 0, kx = 0, ky = 0;
    hf::Walls one = w;
    one.active = hf::wall_bottom;
    hf::add_wall_force(one, x[q], y[q], radius[q], gx, gy, kx, ky);
    f_bottom += gy;
    gy = 0;
    one.active = hf::wall_top;
    hf::add_wall_force(one, x[q], y[q], radius[q], gx, gy, kx, ky);
    f_top -= gy;
  }
  for (index_t i = 0; i < nx; ++i) {
    y_bottom += y[i] / nx;
    y_top += y[(ny - 1) * nx + i] / nx;
  }
  const double strain = (height - (y_top - y_bottom)) / height;  // > 0: shortened
  const double stress = f_top / (nx * a);                          // [Pa m / m] compressive
  const double e_measured = stress / strain, e_eq1 = 2 * k / std::sqrt(3.0);
  const double balance = std::fabs(f_top - f_bottom) / f_top;
  std::printf("relax-lattice: %d particles, %d bonds; cg %s in %d iterations (%d force passes), residual %.2e\n",
              n, nb, r.converged ? "converged" : "did NOT converge", r.iterations,
              r.force_evaluations, r.residual);
  std::printf("wall forces bottom %.6g top %.6g N/m (mismatch %.1e); E measured / eq. 1 = %.4f\n",
              f_bottom, f_top, balance, e_measured / e_eq1);
  const bool ok = r.converged && balance < 1e-6 && std::fabs(e_measured / e_eq1 - 1) < 0.1;
  std::printf("%s\n", ok ? "OK" : "FAILED");
  return ok ? 0 : 1;
}
