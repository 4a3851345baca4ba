// Checkpoint container: a complete state as named datasets and attributes in one HDF5 file,
// written atomically (DIR/.NAME.tmp, flush, fsync, rename, fsync DIR) so a crash or SIGKILL
// while writing leaves the previous checkpoint intact. What goes in is the caller's choice;
// helpers below store and restore the foundation's stores. Arrays round-trip bit-identically.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "hydrofrac/core/bond_store.hpp"
#include "hydrofrac/core/io/h5_file.hpp"
#include "hydrofrac/core/particle_store.hpp"
#include "hydrofrac/core/pressure_grid.hpp"

namespace hf::io {

inline constexpr const char* checkpoint_format = "hydrofrac-checkpoint-1";

class CheckpointWriter {
 public:
  // Starts a checkpoint for `path`, built in memory (the previous checkpoint stays untouched).
  explicit CheckpointWriter(const std::filesystem::path& path);
  ~CheckpointWriter();  // without commit(): nothing is written, `path` is unchanged
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;

  // Named arrays ("particles/x" creates group particles). T: double, float, int8, int32,
  // uint8, uint64.
  template <class T, class A>
  void array(const std::string& name, const std::vector<T, A>& v) {
    array(name, v.data(), v.size());
  }
  template <class T>
  void array(const std::string& name, const T* p, std::size_t n) {
    file_->write(name, p, {static_cast<std::uint64_t>(n)});
  }
  void text(const std::string& name, const std::string& s) { file_->write_string(name, s); }
  // Root attributes: step, time, seeds, names...
  void scalar(const std::string& name, double v) { file_->set_attribute(name, v); }
  void scalar(const std::string& name, std::int64_t v) { file_->set_attribute(name, v); }
  void scalar(const std::string& name, std::uint64_t v) { file_->set_attribute(name, v); }
  void scalar(const std::string& name, const std::string& v) { file_->set_attribute(name, v); }

  H5File& file() { return *file_; }
  // Writes DIR/.NAME.tmp, fsyncs it and renames it over `path`. Throws IoError (full disk...);
  // then the previous checkpoint is still in place.
  void commit();

 private:
  std::filesystem::path path_;
  std::optional<H5File> file_;
};

class CheckpointReader {
 public:
  // Throws IoError if the file is missing, not HDF5, or not a hydrofrac checkpoint.
  explicit CheckpointReader(const std::filesystem::path& path);
  bool has(const std::string& name) const { return file_.exists(name); }
  template <class T>
  std::vector<T> array(const std::string& name) const {
    return file_.read<T>(name);
  }
  std::string text(const std::string& name) const { return file_.read_string(name); }
  bool has_scalar(const std::string& name) const { return file_.has_attribute(name); }
  double scalar_double(const std::string& name) const { return file_.attribute_double(name); }
  std::int64_t scalar_int(const std::string& name) const { return file_.attribute_int(name); }
  std::uint64_t scalar_uint(const std::string& name) const { return file_.attribute_uint(name); }
  std::string scalar_string(const std::string& name) const { return file_.attribute_string(name); }
  const H5File& file() const { return file_; }

 private:
  H5File file_;
};

// The stores, every field, under `group` ("particles", "bonds", "grid").
void save_particles(CheckpointWriter& w, const std::string& group, const ParticleStore& p);
void save_bonds(CheckpointWriter& w, const std::string& group, const BondStore& b);
void save_grid(CheckpointWriter& w, const std::string& group, const PressureGrid& g);
ParticleStore load_particles(const CheckpointReader& r, const std::string& group);
BondStore load_bonds(const CheckpointReader& r, const std::string& group,
                     index_t n_particles);  // rebuilds the incidence lists
PressureGrid load_grid(const CheckpointReader& r, const std::string& group);

}  // namespace hf::io
