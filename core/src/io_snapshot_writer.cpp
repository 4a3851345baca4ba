#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "hydrofrac/core/io/atomic_file.hpp"
#include "hydrofrac/core/io/snapshot_writer.hpp"

namespace hf::io {

namespace fs = std::filesystem;

std::string snapshot_name(std::int64_t step) {
  char b[48];
  std::snprintf(b, sizeof b, "snap_%06lld.h5", static_cast<long long>(step));
  return b;
}

namespace {

using u64 = std::uint64_t;

void write_vector3(H5Group& g, const std::string& name, const double* x, const double* y,
                   std::size_t n) {
  std::vector<double> v(3 * n, 0.0);
  for (std::size_t p = 0; p < n; ++p) {
    v[3 * p] = x[p];
    v[3 * p + 1] = y[p];
  }
  g.write(name, v.data(), {n, 3});
}

void write_field(H5Group& g, const FieldRef& f, std::size_t expected_n,
                 const std::vector<u64>& lead, const char* what) {
  if (f.n != expected_n)
    throw IoError(g.file_name(), std::string(what) + " field '" + f.name + "' has " +
                                     std::to_string(f.n) + " tuples, expected " +
                                     std::to_string(expected_n));
  std::vector<u64> dims = lead;
  if (f.components != 1) dims.push_back(f.components);
  g.write_raw(f.name, f.type, f.data, dims);
}

void write_particles(H5Group& root, const SnapshotFrame& fr) {
  const ParticleStore& p = *fr.particles;
  const auto n = static_cast<std::size_t>(p.size());
  H5Group g = root.create_group("particles");
  std::vector<double> zero(n, 0.0);
  write_vector3(g, "position", p.x.data(), p.y.data(), n);
  std::vector<std::int32_t> vertex(n);
  for (std::size_t k = 0; k < n; ++k) vertex[k] = static_cast<std::int32_t>(k);
  g.write("vertex", vertex);
  g.write("radius", p.radius);
  g.write("fluid_radius", p.fluid_radius);
  g.write("flags", p.flags);
  std::vector<std::uint8_t> broken(n), fixed(n);
  for (std::size_t k = 0; k < n; ++k) {
    broken[k] = (p.flags[k] & particle_has_broken) ? 1 : 0;
    fixed[k] = (p.flags[k] & particle_fixed) ? 1 : 0;
  }
  g.write("has_broken", broken);
  g.write("fixed", fixed);
  if (p.fext_x.size() == n && p.fext_y.size() == n)
    write_vector3(g, "external_force", p.fext_x.data(), p.fext_y.data(), n);
  if (p.x_prev.size() == n && p.y_prev.size() == n) {
    std::vector<double> dx(n), dy(n);
    for (std::size_t k = 0; k < n; ++k) {
      dx[k] = p.x[k] - p.x_prev[k];
      dy[k] = p.y[k] - p.y_prev[k];
    }
    write_vector3(g, "step_displacement", dx.data(), dy.data(), n);
  }
  for (const auto& f : fr.particle_fields) write_field(g, f, n, {n}, "particle");
  for (const auto& v : fr.particle_vectors) {
    if (v.n != n)
      throw IoError(g.file_name(), "particle vector '" + v.name + "' has the wrong length");
    write_vector3(g, v.name, v.x, v.y, n);
  }
}

void write_springs(H5Group& root, const SnapshotFrame& fr) {
  const BondStore& b = *fr.bonds;
  const auto nb = static_cast<std::size_t>(b.size());
  H5Group g = root.create_group("springs");
  std::vector<std::int32_t> conn(2 * nb);
  std::vector<std::uint8_t> intact(nb);
  for (std::size_t e = 0; e < nb; ++e) {
    conn[2 * e] = b.i[e];
    conn[2 * e + 1] = b.j[e];
    intact[e] = b.broken[e] ? 0 : 1;
  }
  g.write("connectivity", conn.data(), {nb, 2});
  g.write("intact", intact);
  g.write("strength", b.strength);
  g.write("rest_length", b.rest);
  for (const auto& f : fr.bond_fields) write_field(g, f, nb, {nb}, "spring");
}

void write_grid(H5Group& root, const SnapshotFrame& fr) {
  const PressureGrid& gr = *fr.grid;
  const auto nx = static_cast<u64>(gr.nx()), ny = static_cast<u64>(gr.ny());
  const std::size_t m = nx * ny;
  H5Group g = root.create_group("grid");
  g.set_attribute("nx", static_cast<std::int64_t>(nx));
  g.set_attribute("ny", static_cast<std::int64_t>(ny));
  g.set_attribute("dx", gr.spacing());
  g.set_attribute("x0", gr.x0());
  g.set_attribute("y0", gr.y0());
  std::vector<double> xs(nx), ys(ny);
  for (u64 i = 0; i < nx; ++i) xs[i] = gr.x0() + static_cast<double>(i) * gr.spacing();
  for (u64 j = 0; j < ny; ++j) ys[j] = gr.y0() + static_cast<double>(j) * gr.spacing();
  g.write("x", xs);
  g.write("y", ys);
  auto scalar = [&](const char* name, const staggered_vector<real>& v) {
    if (v.size() == m) g.write(name, v.data(), {1, ny, nx});
  };
  scalar("P", gr.P);
  scalar("porosity", gr.porosity);
  scalar("permeability", gr.permeability);
  scalar("solid_fraction", gr.solid_fraction);
  scalar("number_density", gr.number_density);
  auto vector = [&](const std::string& name, const double* x, const double* y) {
    std::vector<double> v(3 * m, 0.0);
    for (std::size_t k = 0; k < m; ++k) {
      v[3 * k] = x[k];
      v[3 * k + 1] = y[k];
    }
    g.write(name, v.data(), {1, ny, nx, 3});
  };
  if (gr.vsx.size() == m && gr.vsy.size() == m)
    vector("solid_velocity", gr.vsx.data(), gr.vsy.data());
  for (const auto& f : fr.grid_fields) write_field(g, f, m, {1, ny, nx}, "grid");
  for (const auto& v : fr.grid_vectors) {
    if (v.n != m) throw IoError(g.file_name(), "grid vector '" + v.name + "' has the wrong length");
    vector(v.name, v.x, v.y);
  }
}

}  // namespace

SnapshotWriter::SnapshotWriter(const fs::path& run_dir) : run_dir_(run_dir) {
  std::error_code ec;
  fs::create_directories(run_dir_ / "snapshots", ec);
  if (ec) throw IoError(run_dir_ / "snapshots", errno_message("cannot create", ec.value()));
  for (const auto& de : fs::directory_iterator(run_dir_ / "snapshots", ec)) {
    const std::string n = de.path().filename().string();
    if (n.rfind("snap_", 0) != 0 || de.path().extension() != ".h5") continue;
    try {
      entries_.push_back(describe(de.path()));
    } catch (const IoError&) {
      // a torn or foreign file: not indexed
    }
  }
  std::sort(entries_.begin(), entries_.end(), [](auto& a, auto& b) { return a.step < b.step; });
}

fs::path SnapshotWriter::write(const SnapshotFrame& fr) {
  const fs::path dir = run_dir_ / "snapshots";
  const fs::path path = dir / snapshot_name(fr.step);
  {  // built in memory, then written atomically by close()
    H5File f = H5File::create(path, H5Write::atomic_image);
    f.set_attribute("format", "hydrofrac-snapshot-1");
    f.set_attribute("step", fr.step);
    f.set_attribute("time", fr.time);
    if (fr.particles) write_particles(f, fr);
    if (fr.bonds) {
      if (!fr.particles) throw IoError(path, "springs need the particles (their geometry)");
      write_springs(f, fr);
    }
    if (fr.grid) write_grid(f, fr);
    f.close();
  }
  Entry e = describe(path);
  auto it =
      std::find_if(entries_.begin(), entries_.end(), [&](auto& x) { return x.step == e.step; });
  if (it != entries_.end())
    *it = std::move(e);
  else {
    entries_.push_back(std::move(e));
    std::sort(entries_.begin(), entries_.end(), [](auto& a, auto& b) { return a.step < b.step; });
  }
  rewrite_index();
  return path;
}

void SnapshotWriter::discard_after(std::int64_t step) {
  std::vector<Entry> keep;
  for (auto& e : entries_) {
    if (e.step <= step)
      keep.push_back(std::move(e));
    else
      std::remove((run_dir_ / e.file).c_str());
  }
  entries_ = std::move(keep);
  rewrite_index();
}

void SnapshotWriter::rewrite_index() const {
  atomic_write_file(xdmf_path(), xdmf_document(entries_));
}

}  // namespace hf::io
