// A small RAII wrapper over the HDF5 C API: files, groups, 1D/2D/3D datasets of double, float,
// int8, int32, uint8, uint64 (rank 1 to 4), string datasets, and scalar/string attributes. Every
// HDF5 failure becomes hf::io::IoError naming the file and HDF5's own innermost message; HDF5's
// automatic error printing is switched off (we report it ourselves).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "hydrofrac/core/io/io_error.hpp"

namespace hf::io {

using h5id = std::int64_t;  // hid_t

// Element types the wrapper stores (the file type is the little-endian IEEE/standard type).
enum class DType { f64, f32, i8, i32, u8, u64 };
template <class T>
constexpr DType dtype_of();
template <>
constexpr DType dtype_of<double>() {
  return DType::f64;
}
template <>
constexpr DType dtype_of<float>() {
  return DType::f32;
}
template <>
constexpr DType dtype_of<std::int8_t>() {
  return DType::i8;
}
template <>
constexpr DType dtype_of<std::int32_t>() {
  return DType::i32;
}
template <>
constexpr DType dtype_of<std::uint8_t>() {
  return DType::u8;
}
template <>
constexpr DType dtype_of<std::uint64_t>() {
  return DType::u64;
}
std::size_t dtype_size(DType t);
// XDMF NumberType ("Float", "Int", "UInt", "Char", "UChar") and Precision (bytes) of a type.
const char* xdmf_number_type(DType t);

// Owns one HDF5 identifier (file, group, dataset, dataspace, type, attribute, property list).
class H5Handle {
 public:
  H5Handle() = default;
  explicit H5Handle(h5id id) : id_(id) {}
  H5Handle(H5Handle&& o) noexcept : id_(std::exchange(o.id_, -1)) {}
  H5Handle& operator=(H5Handle&& o) noexcept;
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  ~H5Handle() { reset(); }
  h5id get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  h5id release() { return std::exchange(id_, -1); }  // gives up ownership without closing
  void reset();  // closes (errors on close are ignored here; H5File::close() reports them)

 private:
  h5id id_ = -1;
};

struct DatasetInfo {
  std::string name;         // path relative to the group it was listed from
  DType type = DType::f64;  // nearest DType (strings are reported as u8 with is_string)
  bool is_string = false;
  std::vector<std::uint64_t> dims;  // empty for a scalar dataspace
};

// A group (or the file's root group). Names may be paths "a/b/c"; writing creates the
// intermediate groups. Datasets are written whole, contiguous, row-major (C order).
class H5Group {
 public:
  H5Group create_group(const std::string& name);  // creates (with parents) or opens
  H5Group open_group(const std::string& name) const;
  bool exists(const std::string& name) const;  // link exists (group or dataset)

  template <class T>
  void write(const std::string& name, const T* data, const std::vector<std::uint64_t>& dims) {
    write_raw(name, dtype_of<T>(), data, dims);
  }
  template <class T, class A>
  void write(const std::string& name, const std::vector<T, A>& v) {
    write_raw(name, dtype_of<T>(), v.data(), {static_cast<std::uint64_t>(v.size())});
  }
  void write_raw(const std::string& name, DType type, const void* data,
                 const std::vector<std::uint64_t>& dims);
  void write_string(const std::string& name, const std::string& text);  // any length

  std::vector<std::uint64_t> shape(const std::string& name) const;
  DatasetInfo info(const std::string& name) const;
  // Reads a whole dataset (any rank, flattened row-major), converting to T if the file type
  // differs (same type: bit-identical).
  template <class T>
  std::vector<T> read(const std::string& name) const {
    std::vector<T> v(element_count(name));
    read_raw(name, dtype_of<T>(), v.data(), v.size());
    return v;
  }
  void read_raw(const std::string& name, DType type, void* out, std::size_t count) const;
  std::string read_string(const std::string& name) const;
  std::size_t element_count(const std::string& name) const;
  // Every dataset below this group, recursively, sorted by name.
  std::vector<DatasetInfo> list_datasets() const;

  // Attributes on this group (overwritten if present).
  void set_attribute(const std::string& name, double v);
  void set_attribute(const std::string& name, std::int64_t v);
  void set_attribute(const std::string& name, std::uint64_t v);
  void set_attribute(const std::string& name, int v) { set_attribute(name, std::int64_t{v}); }
  void set_attribute(const std::string& name, const std::string& v);
  void set_attribute(const std::string& name, const char* v) {
    set_attribute(name, std::string(v));
  }
  bool has_attribute(const std::string& name) const;
  double attribute_double(const std::string& name) const;
  std::int64_t attribute_int(const std::string& name) const;
  std::uint64_t attribute_uint(const std::string& name) const;
  std::string attribute_string(const std::string& name) const;

  const std::filesystem::path& file_name() const { return file_; }
  h5id id() const { return h_.get(); }

 protected:
  H5Group() = default;
  H5Group(H5Handle h, std::filesystem::path file) : h_(std::move(h)), file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& what) const;
  H5Handle h_;
  std::filesystem::path file_;
};

// How a new file reaches the disk.
//   atomic_image (default): HDF5 builds the file in memory (core driver); close() writes the
//     image with plain POSIX calls to DIR/.NAME.tmp, fsyncs it and renames it over the
//     target. A full disk or a kill leaves the previous file intact, and HDF5 never sees a
//     failing disk (HDF5 1.10 can crash at exit after a failed write to a real file). Costs
//     memory: the file's size, twice while closing.
//   direct: HDF5 writes the file itself (sec2 driver), for files too large for memory.
enum class H5Write { atomic_image, direct };

class H5File : public H5Group {
 public:
  // Creates a file (an existing one is replaced when it is closed, or at once with direct).
  // Throws IoError if the directory is missing (or, direct, unwritable).
  static H5File create(const std::filesystem::path& path, H5Write mode = H5Write::atomic_image);
  static H5File open_read(const std::filesystem::path& path);
  H5File(H5File&&) noexcept = default;
  H5File& operator=(H5File&&) noexcept = default;
  ~H5File();     // without close(): an atomic_image file is discarded (never written)
  void close();  // writes the file (see H5Write) and reports any failure as IoError

 private:
  using H5Group::H5Group;
  H5Write mode_ = H5Write::direct;
};

// HDF5 objects (files, groups, datasets...) open in this process: 0 when nothing leaks.
std::int64_t open_hdf5_objects();

// Turns HDF5's automatic error printing off (idempotent; called by every entry point here).
void silence_hdf5_errors();

}  // namespace hf::io
