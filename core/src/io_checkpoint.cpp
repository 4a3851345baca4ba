#include <cstdio>

#include "hydrofrac/core/io/atomic_file.hpp"
#include "hydrofrac/core/io/checkpoint.hpp"

namespace hf::io {

CheckpointWriter::CheckpointWriter(const std::filesystem::path& path) : path_(path) {
  file_.emplace(H5File::create(path_, H5Write::atomic_image));
  file_->set_attribute("format", checkpoint_format);
}

CheckpointWriter::~CheckpointWriter() = default;  // uncommitted: the image is discarded

void CheckpointWriter::commit() {
  // The file is built in memory; close() writes DIR/.NAME.tmp, fsyncs it, renames it over
  // NAME and fsyncs DIR (H5Write::atomic_image). On failure the temporary is removed.
  file_->close();
  file_.reset();
}

CheckpointReader::CheckpointReader(const std::filesystem::path& path)
    : file_(H5File::open_read(path)) {
  if (!file_.has_attribute("format") || file_.attribute_string("format") != checkpoint_format)
    throw IoError(path, "not a hydrofrac checkpoint (no format attribute '" +
                            std::string(checkpoint_format) + "')");
}

void save_particles(CheckpointWriter& w, const std::string& g, const ParticleStore& p) {
  w.array(g + "/x", p.x);
  w.array(g + "/y", p.y);
  w.array(g + "/x_prev", p.x_prev);
  w.array(g + "/y_prev", p.y_prev);
  w.array(g + "/radius", p.radius);
  w.array(g + "/fluid_radius", p.fluid_radius);
  w.array(g + "/fx", p.fx);
  w.array(g + "/fy", p.fy);
  w.array(g + "/fext_x", p.fext_x);
  w.array(g + "/fext_y", p.fext_y);
  w.array(g + "/flags", p.flags);
}

ParticleStore load_particles(const CheckpointReader& r, const std::string& g) {
  ParticleStore p;
  p.x = r.array<real>(g + "/x");
  const auto n = p.x.size();
  auto get = [&](const char* name, std::vector<real>& v) {
    v = r.array<real>(g + "/" + name);
    if (v.size() != n)
      throw IoError(r.file().file_name(), g + "/" + name + " has the wrong length");
  };
  get("y", p.y);
  get("x_prev", p.x_prev);
  get("y_prev", p.y_prev);
  get("radius", p.radius);
  get("fluid_radius", p.fluid_radius);
  get("fx", p.fx);
  get("fy", p.fy);
  get("fext_x", p.fext_x);
  get("fext_y", p.fext_y);
  p.flags = r.array<std::uint8_t>(g + "/flags");
  if (p.flags.size() != n) throw IoError(r.file().file_name(), g + "/flags has the wrong length");
  return p;
}

void save_bonds(CheckpointWriter& w, const std::string& g, const BondStore& b) {
  w.array(g + "/i", b.i);
  w.array(g + "/j", b.j);
  w.array(g + "/rest", b.rest);
  w.array(g + "/k", b.k);
  w.array(g + "/strength", b.strength);
  w.array(g + "/broken", b.broken);
}

BondStore load_bonds(const CheckpointReader& r, const std::string& g, index_t n_particles) {
  BondStore b;
  b.i = r.array<index_t>(g + "/i");
  b.j = r.array<index_t>(g + "/j");
  b.rest = r.array<real>(g + "/rest");
  b.k = r.array<real>(g + "/k");
  b.strength = r.array<float>(g + "/strength");
  b.broken = r.array<std::uint8_t>(g + "/broken");
  const auto n = b.i.size();
  if (b.j.size() != n || b.rest.size() != n || b.k.size() != n || b.strength.size() != n ||
      b.broken.size() != n)
    throw IoError(r.file().file_name(), g + ": bond arrays of different lengths");
  for (std::size_t e = 0; e < n; ++e)
    if (b.i[e] < 0 || b.j[e] < 0 || b.i[e] >= n_particles || b.j[e] >= n_particles)
      throw IoError(r.file().file_name(),
                    g + ": bond " + std::to_string(e) + " names a particle that does not exist");
  b.build_incidence(n_particles);
  return b;
}

void save_grid(CheckpointWriter& w, const std::string& g, const PressureGrid& grid) {
  H5Group grp = w.file().create_group(g);
  grp.set_attribute("nx", std::int64_t{grid.nx()});
  grp.set_attribute("ny", std::int64_t{grid.ny()});
  grp.set_attribute("dx", grid.spacing());
  grp.set_attribute("x0", grid.x0());
  grp.set_attribute("y0", grid.y0());
  w.array(g + "/P", grid.P);
  w.array(g + "/porosity", grid.porosity);
  w.array(g + "/permeability", grid.permeability);
  w.array(g + "/solid_fraction", grid.solid_fraction);
  w.array(g + "/vsx", grid.vsx);
  w.array(g + "/vsy", grid.vsy);
  w.array(g + "/number_density", grid.number_density);
}

PressureGrid load_grid(const CheckpointReader& r, const std::string& g) {
  const H5Group grp = r.file().open_group(g);
  PressureGrid grid(static_cast<index_t>(grp.attribute_int("nx")),
                    static_cast<index_t>(grp.attribute_int("ny")), grp.attribute_double("dx"),
                    grp.attribute_double("x0"), grp.attribute_double("y0"));
  auto get = [&](const char* name, staggered_vector<real>& v) {
    const auto in = r.array<real>(g + "/" + name);
    if (in.size() != v.size())
      throw IoError(r.file().file_name(), g + "/" + name + " has the wrong length");
    v.assign(in.begin(), in.end());
  };
  get("P", grid.P);
  get("porosity", grid.porosity);
  get("permeability", grid.permeability);
  get("solid_fraction", grid.solid_fraction);
  get("vsx", grid.vsx);
  get("vsy", grid.vsy);
  get("number_density", grid.number_density);
  return grid;
}

}  // namespace hf::io
