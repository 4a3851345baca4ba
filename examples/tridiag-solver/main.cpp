// Solves batches of tridiagonal systems held in this program's own arrays with
// hydrofrac's batched Thomas solver, in two layouts (line-major and interleaved), and checks
// the solutions against the known x the right-hand sides were made from.
#include <cmath>
#include <cstdio>
#include <vector>

#include <hydrofrac/kernels/thomas.hpp>

namespace {

// Builds a diagonally dominant system per line with the known solution x_k = sin(0.1 k + l),
// stored at [l * line_stride + k * elem_stride]; returns max |x - x_known| after the solve.
template <int W>
double solve_and_check(hf::index_t count, hf::index_t length, std::ptrdiff_t line_stride,
                       std::ptrdiff_t elem_stride) {
  const std::size_t m = static_cast<std::size_t>(count) * length;
  std::vector<double> lower(m), diag(m), upper(m), rhs(m), x(m);
  auto at = [&](hf::index_t l, hf::index_t k) { return l * line_stride + k * elem_stride; };
  for (hf::index_t l = 0; l < count; ++l)
    for (hf::index_t k = 0; k < length; ++k) {
      const auto n = at(l, k);
      lower[n] = -1.0 - 0.1 * std::cos(0.3 * k);
      upper[n] = -1.0 + 0.05 * std::sin(0.7 * l);
      diag[n] = 2.5 + 0.01 * k;
      x[n] = std::sin(0.1 * k + l);
    }
  for (hf::index_t l = 0; l < count; ++l)
    for (hf::index_t k = 0; k < length; ++k) {
      const auto n = at(l, k);
      double r = diag[n] * x[n];
      if (k > 0) r += lower[n] * x[at(l, k - 1)];
      if (k + 1 < length) r += upper[n] * x[at(l, k + 1)];
      rhs[n] = r;
    }
  const hf::index_t slots = 16;  // parallel work items (runs of lines), each with its scratch
  hf::TridiagLinesView<double> v{lower.data(), diag.data(), upper.data(), rhs.data(),
                                 count, length, line_stride, elem_stride};
  std::vector<double> scratch(hf::thomas_scratch_size<W>(v, slots));
  hf::solve_tridiag_lines<W>(hf::Threads{}, v, scratch.data(), slots);
  double err = 0;
  for (std::size_t n = 0; n < m; ++n) err = std::fmax(err, std::fabs(rhs[n] - x[n]));
  return err;
}

}  // namespace

int main() {
  const hf::index_t count = 1000, length = 64;
  // Line-major: line l is contiguous (rows of a row-major array).
  const double e1 = solve_and_check<4>(count, length, length, 1);
  // Interleaved: element k of all lines is contiguous (columns of a row-major array):
  // line_stride 1, so each work item eliminates its lines together, row by row, in one
  // vectorised loop per row (W does not matter here).
  const double e2 = solve_and_check<4>(count, length, 1, count);
  std::printf("tridiag-solver: %d lines of %d unknowns, max error line-major %.3g, interleaved %.3g\n",
              count, length, e1, e2);
  const bool ok = e1 < 1e-12 && e2 < 1e-12;
  std::printf("%s\n", ok ? "OK" : "FAILED");
  return ok ? 0 : 1;
}
